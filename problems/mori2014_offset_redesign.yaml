# The paper's offset-caster study (Mori, ch. 4.2), done by IPOPT instead of ten hand trials.
#
# Start from the zero-offset layout, move the kingpin 20 mm rearward of the wheel centre
# exactly as the paper does (both ball joints +20 mm in Y, held), and let the pivots the
# author moved -- the lower-arm body pivots' heights and the inner tie-rod height -- move,
# together with the inner tie-rod fore-aft position and the upper-arm body pivots' heights.
#
# The hard constraints hold the result at least as good as the paper's hand-tuned offset
# layout (problems/mori2014_offset.yaml) on the figures it was tuned for:
#   max |toe change| over ±60 mm at rack 0      paper 0.3046 deg
#   static kinematic roll-centre shift           paper 14.09 mm (64.59 vs 78.68 mm)
#   side-view swing-arm angle change             paper 0.955 deg (7.233 vs 6.278 deg)
# and the objective drives toe change to zero and body camber onto the zero-offset curve
# (paper: 0.0187 deg RMS deviation), with the roll centre and pitch geometry pulled towards
# the zero-offset values.
name: mori2014-offset-redesign
description: >
  Offset caster by IPOPT: kingpin 20 mm behind the wheel centre, zero-offset camber
  behaviour and near-zero bump steer restored by moving the lower-arm body pivots, the inner
  tie-rod joint and the upper-arm body pivots.
start: mori2014_zero_offset.yaml
set:                                  # the kingpin offset, as in the paper, held fixed
  lower_ball_joint.y: 10
  upper_ball_joint.y: 55
design:                               # packaging box, mm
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
  - {quantity: toe_change, rack: 0, target: 0, weight: 10}                                  # ①
  - {quantity: camber, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 10}     # ②
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 0.001}
  - {quantity: side_view_swing_arm_angle, stroke: 0, rack: 0, target: {layout: mori2014_zero_offset.yaml}, weight: 1}
constraints:
  - {quantity: toe_change, rack: 0, min: -0.304602, max: 0.304602}                # paper's max |toe change|
  - {quantity: roll_centre_height, stroke: 0, rack: 0, min: 64.5915, max: 92.7621}  # within the paper's 14.09 mm shift
  - {quantity: side_view_swing_arm_angle, stroke: 0, rack: 0, min: 5.32309, max: 7.23343}  # within the paper's 0.955 deg
  - {quantity: ground_camber, stroke: 60, rack: 50, max: -0.5}                   # negative to the ground in hard cornering
solver: {tol: 1.0e-9, max_iter: 500}
