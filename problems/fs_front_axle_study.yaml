# A study of dwbopt's Formula Student front axle: the axle as drawn against the axle designed
# by fs_front_axle_design.yaml, on the figures that design was for.  `dwbopt study` writes
# results/fs-front-axle-study/.
name: fs-front-axle-study
title: the front axle as drawn and as designed
description: >
  The drawn axle has little Ackermann, no anti-dive and some bump steer. The design problem
  moves the steering arm, the inner tie-rod joint and the arms' body pivots inside their
  packaging boxes for 40 % Ackermann at full lock, 20 % anti-dive, 0.6 deg of outer-wheel
  camber per degree of body roll and no bump steer.
layouts:
  as drawn: fs_front_axle.yaml
problems:
  designed: {problem: fs_front_axle_design.yaml, folder: design}
reference: as drawn                 # the design must be at least as good on every figure
states: {stroke: -30:30:1, rack: [0, 15, 30]}
figures:
  bump_steer: {quantity: toe_change, stroke: -30:30:1, measure: max_abs}
  ackermann_full_lock: {quantity: ackermann, rack: [-30, 30], measure: mean, better: {target: 40}}
  anti_dive: {quantity: anti_dive, better: {target: 20}}
  roll_camber: {quantity: roll_camber, roll: [1, 2], measure: mean, better: {target: 0.6}}
  steering_ratio: {quantity: steering_ratio, better: none}
  camber_gain: {quantity: camber_gain, better: none}
  roll_centre_height: {quantity: roll_centre_height, better: none}
  caster_trail: {quantity: caster_trail, better: none}
spreads:
  camber_at_equal_steer: {quantity: camber, along: steer_angle, lower_arm_angle: 0, rack: -30:30:1}
