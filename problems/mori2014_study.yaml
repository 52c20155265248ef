# The main job: the paper's offset-caster study (Mori, ch. 4.2).  `dwbopt study` solves the
# redesign problem and compares the zero-offset layout, the paper's hand-tuned offset layout
# and dwbopt's offset layout in the paper's figures, writing results/mori2014/.
name: mori2014
problem: mori2014_offset_redesign.yaml
reference: mori2014_zero_offset.yaml    # the behaviour to keep (first column of the comparison)
paper: mori2014_offset.yaml             # the hand-tuned layout to match or beat
