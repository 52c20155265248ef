# Solved by dwbopt from fs_fvsa_two_ways.yaml: solved: optimal to the requested tolerance
name: fs-fvsa-two-ways
description: solved by dwbopt from fs_fvsa_two_ways.yaml
corner:
  hardpoints:
    lower_rear_pivot: [235, 200, 112]
    lower_ball_joint: [560, 5, 125]
    lower_front_pivot: [230, -180, 105]
    upper_rear_pivot: [290, 180, 296]
    upper_ball_joint: [545, 20, 385]
    upper_front_pivot: [285, -150, 362.970493]
    tie_rod_outer: [565, 68, 170]
    tie_rod_inner: [225, 75, 165]
    damper_body: [270, 40, 520]
    damper_arm: [500, 10, 140]
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0
  rack_travel_per_revolution: 90
packaging:
  upper_front_pivot.z: [300, 600]
