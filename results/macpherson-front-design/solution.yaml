# Solved by dwbopt from macpherson_front_design.yaml: solved: optimal to the requested tolerance
name: macpherson-front-design
description: solved by dwbopt from macpherson_front_design.yaml
corner:
  type: macpherson
  hardpoints:
    lower_rear_pivot: [400, 280, 150]
    lower_ball_joint: [720, 10, 180]
    lower_front_pivot: [380, -80, 206.156717]
    strut_top: [560, 79.467566, 870]
    strut_lower: [690, 20, 450]
    tie_rod_outer: [690, 140, 260]
    tie_rod_inner: [300, 120, 263.108819]
    spindle_point: [700, 0, 305]
    arb_axis_a: [600, 200, 230]
    arb_axis_b: [-600, 200, 230]
    arb_lever: [600, 0, 230]
    droplink_end: [660, 10, 430]
  spindle_length: 80
  static_toe: 0.1
  static_camber: -0.5
  tire_radius: 300
  tire_diameter: 632
  actuation:
    spring_rate: 25
  anti_roll_bar:
    droplink_on: upright
vehicle:
  wheelbase: 2650
  cg_height: 550
  front_brake_fraction: 0.7
  front_drive_fraction: 1
  rack_travel_per_revolution: 50
packaging:
  lower_front_pivot.z: [150, 260]
  lower_rear_pivot.z: [150, 260]
  tie_rod_inner.y: [120, 180]
  tie_rod_inner.z: [200, 320]
  strut_top.y: [40, 110]
