# The paper's trade-off, traced: bump steer against keeping the zero-offset camber curve, for
# the offset-caster corner with the flagship's packaging box and hard constraints
# (mori2014_offset_redesign.yaml).  The paper's author walked it by hand in ten trials; here it
# is a Pareto front by the ε-constraint method, with the paper's hand layout and dwbopt's
# flagship (the redesign's solution, which weights the two goals equally) drawn on it.
name: mori2014-pareto
description: >
  Bump steer (group bump_steer: toe change over ±60 mm at rack 0) against the camber curve
  (group camber: body camber against the zero-offset layout's, rack 0) for the paper's
  offset-caster corner.
start: mori2014_zero_offset.yaml
set:
  lower_ball_joint.y: 10
  upper_ball_joint.y: 55
design:
  lower_rear_pivot.z:  [-110, -60]
  lower_front_pivot.z: [-130, -70]
  tie_rod_inner.z:     [-50, 0]
  tie_rod_inner.y:     [105, 145]
  upper_front_pivot.z: [285, 325]
  upper_rear_pivot.z:  [255, 295]
grid:
  wheel_stroke: -60:60:10
  rack_stroke: [0, 25, 50]
targets:
  - {quantity: toe_change, rack: 0, target: 0, weight: 10, group: bump_steer}
  - {quantity: camber, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 10, group: camber}
constraints:
  - {quantity: toe_change, rack: 0, min: -0.304602, max: 0.304602}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, min: 64.5915, max: 92.7621}
  - {quantity: side_view_swing_arm_angle, stroke: 0, rack: 0, min: 5.32309, max: 7.23343}
  - {quantity: ground_camber, stroke: 60, rack: 50, max: -0.5}
pareto:
  between: [bump_steer, camber]     # minimise bump steer with the camber term ≤ ε
  points: 11
  show:
    - {layout: mori2014_offset.yaml, label: "paper's hand layout"}
    - {solution_of: mori2014_offset_redesign.yaml, label: "dwbopt flagship"}
solver: {tol: 1.0e-9, max_iter: 500}
