# The Formula Student front axle of fs_front_axle.yaml (dwbopt's own construction, not a real
# car) with its steering arm tucked deep inside the 13-inch rim, and the envelopes of its
# packaging: the rim's barrel (300 mm inside, a 7-inch width), an 18 mm tie rod, 20 mm arm
# tubes, a brake caliper on the upright, the chassis' lower frame rail and the floor.  At full
# lock (rack -30 mm) the tie rod runs into the rim, worst at full bump.
name: fs-rim-corner
description: Formula Student front corner whose tie rod fouls the rim at full lock (dwbopt example)
corner:
  hardpoints:              # mm, body frame: X to the left, Y rearward, Z up
    lower_front_pivot: [230, -180, 105]
    lower_rear_pivot:  [235, 200, 112]
    lower_ball_joint:  [560, 5, 125]
    upper_front_pivot: [285, -150, 300]
    upper_rear_pivot:  [290, 180, 296]
    upper_ball_joint:  [545, 20, 385]
    tie_rod_outer:     [595, 100, 165]     # steering arm behind the axle, deep in the rim
    tie_rod_inner:     [225, 105, 160]
    damper_body:       [270, 40, 520]
    damper_arm:        [500, 10, 140]
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
  envelopes:
    members: {tie_rod: 18, lower_front_leg: 20, lower_rear_leg: 20, upper_front_leg: 20,
              upper_rear_leg: 20, damper: 45}
    rim: {inner_diameter: 300, width: 180, offset: 0}
    caliper: {a: [590, -95, 300], b: [590, -20, 345], diameter: 45}
    chassis:
      - {name: lower_rail, tube: [[215, -400, 90], [215, 400, 90]], diameter: 25}
      - {name: floor, plane: {point: [0, 0, 40], normal: [0, 0, 1]}}
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0.0
  brakes: outboard
  axle: front
  rack_travel_per_revolution: 90      # mm of rack per steering-wheel turn
