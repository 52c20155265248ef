# A problem with two distinct local optima, for `dwbopt explore`: a front-view swing arm of
# 1500 mm is met in two mirror-image ways, with the arms converging (the instant centre
# 1.5 m inboard, the usual design) or diverging (1.5 m outboard).  A weak roll-centre target
# tells them apart: the inboard centre also gives a roll centre above the ground.
name: fs-fvsa-two-ways
description: >
  Front-view swing-arm length 1500 mm with one free coordinate, the upper arm's front pivot
  height: reached with the instant centre inboard and again outboard of the wheel.
start: fs_front_axle.yaml
design:
  upper_front_pivot.z: [300, 600]   # a construct: far beyond any real packaging box
grid:
  wheel_stroke: [0]
  rack_stroke: [0]
targets:
  - {quantity: front_view_swing_arm_length, target: 1500, weight: 1.0e-4}
  - {quantity: roll_centre_height, target: 20, weight: 1.0e-4}
