"""The symbolic corner: parameter spec, layout value, linkage checks and kinematics (no files)."""
