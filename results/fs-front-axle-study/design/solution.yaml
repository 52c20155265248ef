# Solved by dwbopt from fs_front_axle_design.yaml: solved: optimal to the requested tolerance
name: fs-front-axle-design
description: solved by dwbopt from fs_front_axle_design.yaml
corner:
  hardpoints:
    lower_rear_pivot: [235, 200, 119.850205]
    lower_ball_joint: [560, 5, 125]
    lower_front_pivot: [230, -180, 106.639397]
    upper_rear_pivot: [250.0187, 180, 320.843529]
    upper_ball_joint: [545, 20, 385]
    upper_front_pivot: [245.01905, -150, 324.877849]
    tie_rod_outer: [525.542335, 93.823411, 173.762037]
    tie_rod_inner: [225, 48.323488, 151.332863]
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
  tie_rod_outer.x: [525, 605]
  tie_rod_outer.y: [38, 98]
  tie_rod_outer.z: [155, 185]
  tie_rod_inner.y: [45, 105]
  tie_rod_inner.z: [150, 180]
  lower_front_pivot.z: [90, 120]
  lower_rear_pivot.z: [97, 127]
  upper_front_pivot.x: [245, 325]
  upper_front_pivot.z: [275, 325]
  upper_rear_pivot.x: [250, 330]
  upper_rear_pivot.z: [271, 321]
