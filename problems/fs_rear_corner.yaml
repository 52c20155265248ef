# A Formula Student-style rear corner (dwbopt's own example, not a real car), the rear of the car
# in fs_car.yaml: wishbones a little lower and wider-based than the front's, a toe link behind
# the axle from the upright to a fixed chassis point (the tie rod with the rack fixed), a pushrod
# from the lower arm to a rocker, the damper lying across the chassis from the rocker, and a
# U-bar across the car whose drop links run to the rockers.  The left corner is given; the
# right one is its mirror image.  No steering: the tie rod's inner end is the toe link's chassis
# pickup.
name: fs-rear-corner
description: Formula Student-style rear corner, pushrod and rocker, anti-roll bar, toe link (dwbopt example)
corner:
  hardpoints:              # mm, rear axle frame: X to the left, Y rearward, Z up
    lower_front_pivot: [215, -200, 110]
    lower_rear_pivot:  [220, 190, 115]
    lower_ball_joint:  [555, 10, 122]
    upper_front_pivot: [270, -170, 290]
    upper_rear_pivot:  [275, 160, 292]
    upper_ball_joint:  [535, 15, 378]
    tie_rod_outer:     [550, 95, 160]      # toe link behind the axle
    tie_rod_inner:     [220, 120, 150]
    rod_outboard:      [515, 15, 142]      # on the lower arm
    rod_inboard:       [270, 15, 425]      # on the rocker
    rocker_axis_a:     [235, -15, 385]
    rocker_axis_b:     [235, 45, 385]
    damper_arm:        [210, 15, 435]      # on the rocker
    damper_body:       [40, 15, 450]
    arb_axis_a:        [-200, 90, 325]     # the bar across the car, behind the rockers
    arb_axis_b:        [200, 90, 325]
    arb_lever:         [165, 20, 325]
    droplink_end:      [220, 25, 395]      # on the rocker
  wheel_centre: [595, 0, 250]
  static_toe: 0.2
  static_camber: -1.0
  tire_radius: 250
  tire_diameter: 520
  actuation: {type: pushrod, rod_on: lower_arm, spring_rate: 60}
  anti_roll_bar: {droplink_on: rocker, rate: 4000}
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0.0
  brakes: outboard
  axle: rear
