# A Formula Student-sized front axle of dwbopt's own construction (not a real car): 13-inch
# wheels, wheelbase 1530 mm, track about 1200 mm, centre of gravity 280 mm above the ground.
# The left corner is given; the right one is its mirror image.  The ground is Z = 0, the
# wheel centre's height is the loaded tyre radius.
name: fs-front-axle
description: Formula Student-sized front axle (dwbopt example), left corner and its mirror image
corner:
  hardpoints:              # mm, body frame: X to the left, Y rearward, Z up
    lower_front_pivot: [230, -180, 105]
    lower_rear_pivot:  [235, 200, 112]
    lower_ball_joint:  [560, 5, 125]
    upper_front_pivot: [285, -150, 300]
    upper_rear_pivot:  [290, 180, 296]
    upper_ball_joint:  [545, 20, 385]
    tie_rod_outer:     [565, 68, 170]      # steering arm behind the axle
    tie_rod_inner:     [225, 75, 165]
    damper_body:       [270, 40, 520]
    damper_arm:        [500, 10, 140]
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0.0
  brakes: outboard
  axle: front
  rack_travel_per_revolution: 90      # mm of rack per steering-wheel turn
