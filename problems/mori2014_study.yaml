# The main job: the paper's offset-caster study (Mori, ch. 4.2).  `dwbopt study` solves the
# redesign problem and compares the zero-offset layout, the paper's hand-tuned offset layout
# and dwbopt's offset layout on the figures the paper's layout was tuned for, writing
# results/mori2014/.
name: mori2014
title: the offset-caster study
description: >
  The kingpin moved 20 mm behind the wheel centre ("offset caster") lowers the caster trail
  at the same caster angle. The paper's author restored bump steer and the camber curve by
  hand in ten trials; dwbopt's layout is solved for the same aims. Both are compared with
  the zero-offset layout, whose behaviour they aim to keep.
layouts:
  zero offset: mori2014_zero_offset.yaml
  offset (paper): mori2014_offset.yaml
problems:
  offset (dwbopt): {problem: mori2014_offset_redesign.yaml, folder: redesign}
reference: offset (paper)          # dwbopt's layout must be at least as good on every figure
states: {stroke: -60:60:1, rack: [0, 25, 50]}     # the paper's Fig. 14-16
figures:
  max_toe_change:
    label: max |toe change| over ±60 mm at rack 0 [deg]
    quantity: toe_change
    stroke: -60:60:1
    measure: max_abs
  camber_rms_deviation:
    label: RMS deviation of body camber from the zero-offset curve, rack 0 [deg]
    quantity: camber
    stroke: -60:60:1
    measure: rms
    versus: zero offset
  roll_centre_shift:
    label: static kinematic roll-centre height shift from zero offset [mm]
    quantity: roll_centre_height
    measure: max_abs
    versus: zero offset
  swing_arm_angle_change:
    label: change of the side-view swing-arm angle from zero offset [deg]
    quantity: side_view_swing_arm_angle
    measure: max_abs
    versus: zero offset
  caster_trail: {label: "static caster trail [mm]", quantity: caster_trail, better: none}
  caster: {label: "static caster [deg]", quantity: caster, better: none}
  ground_camber_60_rack_50:
    label: ground camber at +60 mm bump, rack 50 mm [deg]
    quantity: ground_camber
    stroke: 60
    rack: 50
    better: none
  steer_25:
    label: steer angle at rack 25 mm, θ_L = 0 [deg]
    quantity: steer_angle
    lower_arm_angle: 0
    rack: 25
    better: none
  steer_50:
    label: steer angle at rack 50 mm, θ_L = 0 [deg]
    quantity: steer_angle
    lower_arm_angle: 0
    rack: 50
    better: none
spreads:
  # The paper's Fig. 16: camber follows the tyre's steer angle, not the rack stroke.
  camber_at_equal_steer: {quantity: camber, along: steer_angle, lower_arm_angle: 0, rack: -50:50:1}
  camber_at_equal_rack: {quantity: camber, along: rack_stroke, lower_arm_angle: 0, rack: -50:50:1}
