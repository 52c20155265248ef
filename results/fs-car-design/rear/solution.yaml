# Solved by dwbopt from fs_car_rear_design.yaml: solved: optimal to the requested tolerance
name: fs-car-rear-design
description: solved by dwbopt from fs_car_rear_design.yaml
corner:
  hardpoints:
    lower_rear_pivot: [220, 190, 93.036233]
    lower_ball_joint: [555, 10, 122]
    lower_front_pivot: [215, -200, 126.8889]
    upper_rear_pivot: [275, 160, 292]
    upper_ball_joint: [535, 15, 378]
    upper_front_pivot: [270, -170, 290]
    tie_rod_outer: [550, 95, 160]
    tie_rod_inner: [220, 159.975226, 128.715751]
    damper_body: [40, 15, 450]
    damper_arm: [210, 15, 435]
    rod_outboard: [515, 15, 142]
    rod_inboard: [270, 15, 425]
    rocker_axis_a: [235, -15, 385]
    rocker_axis_b: [235, 45, 385]
    arb_axis_a: [-200, 90, 325]
    arb_axis_b: [200, 90, 325]
    arb_lever: [165, 20, 325]
    droplink_end: [220, 25, 395]
  wheel_centre: [595, 0, 250]
  static_toe: 0.2
  static_camber: -1
  tire_radius: 250
  tire_diameter: 520
  actuation:
    type: pushrod
    spring_rate: 65.732841804
  anti_roll_bar:
    droplink_on: rocker
    rate: 1219.801953761
vehicle:
  wheelbase: 1530
  cg_height: 282.939469189
  front_brake_fraction: 0.65
  front_drive_fraction: 0
  axle: rear
packaging:
  tie_rod_inner.y: [80, 160]
  tie_rod_inner.z: [100, 200]
  lower_front_pivot.z: [85, 135]
  lower_rear_pivot.z: [90, 140]
