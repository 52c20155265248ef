# A MacPherson front corner of a compact front-wheel-drive road car, of dwbopt's own
# construction (not a real car, and not from a published drawing): a lower A-arm, a strut
# clamped in the upright that slides through its top mount, the tie rod behind the axle, and an
# anti-roll bar whose drop link hangs from the strut.  The steering axis runs from the lower
# ball joint to the top mount: about 13 deg of kingpin inclination and 4 deg of caster.
# Wheel: 205/55 R16, 300 mm loaded radius.
name: macpherson-front
description: MacPherson front corner (dwbopt construction), left corner and its mirror image
corner:
  type: macpherson
  hardpoints:                 # mm, body frame: X outboard (left), Y rearward, Z up
    lower_front_pivot: [380, -80, 230]
    lower_rear_pivot:  [400, 280, 240]
    lower_ball_joint:  [720, 10, 180]
    strut_top:         [560, 60, 870]    # the top mount, on the body
    strut_lower:       [690, 20, 450]    # the strut's axis through the upright's clamp
    tie_rod_inner:     [300, 150, 280]
    tie_rod_outer:     [690, 140, 260]
    spindle_point:     [700, 0, 305]
    arb_axis_a:        [600, 200, 230]
    arb_axis_b:        [-600, 200, 230]
    arb_lever:         [600, 0, 230]
    droplink_end:      [660, 10, 430]    # on the strut
  spindle_length: 80
  static_toe: 0.1
  static_camber: -0.5
  tire_radius: 300
  tire_diameter: 632
  actuation: {spring_rate: 25}
  anti_roll_bar: {droplink_on: upright}
vehicle:
  axle: front
  wheelbase: 2650
  cg_height: 550
  front_brake_fraction: 0.7
  front_drive_fraction: 1.0       # front-wheel drive
  brakes: outboard
  rack_travel_per_revolution: 50
