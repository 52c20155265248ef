# Solved by dwbopt from fs_pushrod_loads_design.yaml: solved: optimal to the requested tolerance
name: fs-pushrod-loads-design
description: solved by dwbopt from fs_pushrod_loads_design.yaml
corner:
  hardpoints:
    lower_rear_pivot: [235, 200, 112]
    lower_ball_joint: [560, 5, 125]
    lower_front_pivot: [230, -180, 105]
    upper_rear_pivot: [290, 180, 296]
    upper_ball_joint: [545, 20, 385]
    upper_front_pivot: [285, -150, 300]
    tie_rod_outer: [565, 68, 170]
    tie_rod_inner: [225, 45.000058, 135.896377]
    damper_body: [45, 15, 455]
    damper_arm: [233.117747, 15, 485]
    rod_outboard: [545, 15, 160]
    rod_inboard: [304.867851, 15, 427.924896]
    rocker_axis_a: [240, -15, 390]
    rocker_axis_b: [240, 45, 390]
    arb_axis_a: [-200, -40, 330]
    arb_axis_b: [200, -40, 330]
    arb_lever: [170, 30, 330]
    droplink_end: [203.210313, 25, 414.151318]
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
  actuation:
    type: pushrod
    spring_rate: 35
  anti_roll_bar:
    droplink_on: rocker
    rate: 8000
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0
  rack_travel_per_revolution: 90
packaging:
  rod_outboard.x: [495, 545]
  rod_outboard.z: [130, 160]
  rod_inboard.x: [230, 320]
  rod_inboard.z: [385, 475]
  damper_arm.x: [170, 260]
  damper_arm.z: [395, 485]
  droplink_end.x: [195, 255]
  droplink_end.z: [370, 430]
  tie_rod_inner.y: [45, 105]
  tie_rod_inner.z: [125, 205]
