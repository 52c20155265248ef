# Robust design (dwbopt's own example on the paper's corner): the offset-caster redesign of
# mori2014_offset_redesign.yaml with hard limits that bind, held for every corner built within
# the tolerances of mori2014_tolerances.yaml (±0.5 mm, the inner tie-rod joint ±0.3 mm,
# ± = 3σ) at their linear worst case.  `dwbopt solve` also solves the same problem without
# tolerances and checks both solutions by Monte Carlo.
name: mori2014-robust
description: >
  The offset-caster redesign with a roll centre at least 80 mm high, the ground camber at
  full bump and 50 mm rack at most -0.65 deg and bump steer within ±0.35 deg, for every
  corner built within its hardpoint tolerances.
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
  - {quantity: toe_change, rack: 0, target: 0, weight: 10}
  - {quantity: camber, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 10}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 0.001}
  - {quantity: side_view_swing_arm_angle, stroke: 0, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 1}
constraints:
  - {quantity: toe_change, rack: 0, min: -0.35, max: 0.35}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, min: 80}
  - {quantity: ground_camber, stroke: 60, rack: 50, max: -0.65}
tolerances: mori2014_tolerances.yaml
robust: worst_case
solver: {tol: 1.0e-9, max_iter: 500}
