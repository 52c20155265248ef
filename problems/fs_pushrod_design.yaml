# Design the pushrod corner's rocker (fs_pushrod_corner.yaml): a linear motion ratio of 1.0
# over the wheel's travel, an anti-roll bar that twists 0.4 deg per mm of one wheel's travel,
# and no bump steer, with the rocker's points and the inner tie-rod joint inside their
# packaging boxes and the rocker turning less than 25 deg either way.
name: fs-pushrod-design
description: >
  A linear 1.0 motion ratio and a 0.4 deg/mm anti-roll bar on a Formula Student pushrod
  corner (dwbopt's own example): the rocker's three joints and the inner tie-rod joint
  move within their boxes.
start: fs_pushrod_corner.yaml
design:
  rod_inboard:   {x: {within: 30}, z: {within: 30}}
  damper_arm:    {x: {within: 30}, z: {within: 30}}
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
solver: {tol: 1.0e-9, max_iter: 500}
