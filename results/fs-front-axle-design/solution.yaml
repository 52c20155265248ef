# Solved by dwbopt from fs_front_axle_design.yaml: solved: optimal to the requested tolerance
name: fs-front-axle-design
description: solved by dwbopt from fs_front_axle_design.yaml
corner:
  hardpoints:
    lower_rear_pivot: [235, 200, 119.850204571]
    lower_ball_joint: [560, 5, 125]
    lower_front_pivot: [230, -180, 106.639397116]
    upper_rear_pivot: [250.018699564, 180, 320.843529414]
    upper_ball_joint: [545, 20, 385]
    upper_front_pivot: [245.019050449, -150, 324.877848957]
    tie_rod_outer: [525.542335298, 93.823411028, 173.762036696]
    tie_rod_inner: [225, 48.323488133, 151.332862573]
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
