# A Formula Student-style front corner with a pushrod to a rocker and an anti-roll bar (dwbopt's
# own example, not a real car): the arms, steering and wheel of fs_front_axle.yaml; a pushrod
# from the lower arm near its ball joint up to a rocker on the chassis, the damper lying across
# the chassis from the rocker, and a U-bar across the front bulkhead whose drop links run to
# the rockers.  The left corner is given; the right one is its mirror image.
name: fs-pushrod-corner
description: Formula Student-style front corner, pushrod and rocker, anti-roll bar (dwbopt example)
corner:
  hardpoints:              # mm, body frame: X to the left, Y rearward, Z up
    lower_front_pivot: [230, -180, 105]
    lower_rear_pivot:  [235, 200, 112]
    lower_ball_joint:  [560, 5, 125]
    upper_front_pivot: [285, -150, 300]
    upper_rear_pivot:  [290, 180, 296]
    upper_ball_joint:  [545, 20, 385]
    tie_rod_outer:     [565, 68, 170]
    tie_rod_inner:     [225, 75, 165]
    rod_outboard:      [520, 15, 145]      # on the lower arm
    rod_inboard:       [275, 15, 430]      # on the rocker
    rocker_axis_a:     [240, -15, 390]
    rocker_axis_b:     [240, 45, 390]
    damper_arm:        [215, 15, 440]      # on the rocker
    damper_body:       [45, 15, 455]
    arb_axis_a:        [-200, -40, 330]    # the bar across the car
    arb_axis_b:        [200, -40, 330]
    arb_lever:         [170, 30, 330]
    droplink_end:      [225, 25, 400]      # on the rocker
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
  actuation: {type: pushrod, rod_on: lower_arm, spring_rate: 35}
  # The bar's torsional rate, N·mm per degree of twist: it twists about 5.3° per degree of body
  # roll, so it adds about 8000 × 5.3² N·mm ≈ 225 N·m per degree of roll (dwbopt loads --roll).
  anti_roll_bar: {droplink_on: rocker, rate: 8000}
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0.0
  brakes: outboard
  axle: front
  rack_travel_per_revolution: 90
