# The pushrod corner's design (fs_pushrod_design.yaml: a linear 1.0 motion ratio, a 0.4 deg/mm
# anti-roll bar, no bump steer) with its pushrod's load held: under the Formula Student load
# cases of fs_load_cases.yaml, at every state of the wheel's travel, the pushrod's compression
# stays below 5.75 kN (6.34 kN at the start, in the kerb strike at full bump) and its buckling
# factor of safety above 6.  The pushrod's outboard joint may move along the lower arm and the
# rocker's joints within their boxes.
name: fs-pushrod-loads-design
description: >
  The pushrod corner's motion ratio, anti-roll bar and bump steer with the pushrod's peak
  compression cut from 6.34 kN to 5.75 kN under six load cases (dwbopt's own example).
start: fs_pushrod_corner.yaml
loads: fs_load_cases.yaml
design:
  rod_outboard:  {x: {within: 25}, z: {within: 15}}
  rod_inboard:   {x: {within: 45}, z: {within: 45}}
  damper_arm:    {x: {within: 45}, z: {within: 45}}
  droplink_end:  {x: {within: 30}, z: {within: 30}}
  tie_rod_inner: {y: {within: 30}, z: {within: 40}}
grid:
  wheel_stroke: -30:30:10
  rack_stroke: 0
normalise: mean
targets:
  - {quantity: motion_ratio, target: 1.0, weight: 10000}
  - {quantity: arb_ratio, target: -0.4, stroke: 0, weight: 10000}
  - {quantity: toe_change, target: 0, weight: 100}
constraints:
  - {quantity: rocker_angle, min: -25, max: 25}
  - {quantity: damper_length, min: 120, max: 260}
  - {load: axial_force, member: pushrod, case: all, min: -5750}
  - {load: buckling_utilisation, member: pushrod, case: all, max: 0.1667}
solver: {tol: 1.0e-9, max_iter: 500}
