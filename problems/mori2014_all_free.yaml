# Every hardpoint of the paper's offset-caster layout free within ±5 mm on every axis: 33
# coordinates, the size of a real design's freedom (the flagship frees 6).  A benchmark problem
# (`dwbopt bench` races IPOPT against black-box searches on it), and a design of its own: the
# flagship's targets, its hard limits, and a motion ratio held near the paper's.
name: mori2014-all-free
description: >
  The paper's offset layout with all 33 hardpoint coordinates free within ±5 mm: bump steer,
  the zero-offset camber curve, roll centre and pitch geometry, with hard limits.
start: mori2014_offset.yaml
design:                               # ±5 mm about the start, every coordinate
  lower_rear_pivot:    {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  lower_ball_joint:    {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  lower_front_pivot:   {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  upper_rear_pivot:    {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  upper_ball_joint:    {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  upper_front_pivot:   {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  tie_rod_outer:       {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  tie_rod_inner:       {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  spindle_point:       {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  damper_body:         {x: {within: 5}, y: {within: 5}, z: {within: 5}}
  damper_arm:          {x: {within: 5}, y: {within: 5}, z: {within: 5}}
grid:
  wheel_stroke: -60:60:20
  rack_stroke: [0, 25]
targets:
  - {quantity: toe_change, rack: 0, target: 0, weight: 10}
  - {quantity: camber, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 10}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 0.001}
  - {quantity: side_view_swing_arm_angle, stroke: 0, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 1}
constraints:
  - {quantity: toe_change, rack: 0, min: -0.2, max: 0.2}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, min: 60}
  - {quantity: ground_camber, stroke: 60, rack: 25, max: -0.3}
  - {quantity: motion_ratio, stroke: 0, rack: 0, min: 0.7, max: 0.9}
solver: {tol: 1.0e-9, max_iter: 500}
