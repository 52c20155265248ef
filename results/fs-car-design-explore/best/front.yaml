# Solved by dwbopt from fs_car_front_design.yaml: solved: optimal to the requested tolerance
name: fs-car-front-design
description: solved by dwbopt from fs_car_front_design.yaml
corner:
  hardpoints:
    lower_rear_pivot: [235, 200, 87.000009]
    lower_ball_joint: [560, 5, 125]
    lower_front_pivot: [230, -180, 121.483683]
    upper_rear_pivot: [290, 180, 296]
    upper_ball_joint: [545, 20, 385]
    upper_front_pivot: [285, -150, 300]
    tie_rod_outer: [565, 68, 170]
    tie_rod_inner: [225, 35.000846, 136.108446]
    damper_body: [45, 15, 455]
    damper_arm: [215, 15, 440]
    rod_outboard: [520, 15, 145]
    rod_inboard: [275, 15, 430]
    rocker_axis_a: [240, -15, 390]
    rocker_axis_b: [240, 45, 390]
    arb_axis_a: [-200, -40, 330]
    arb_axis_b: [200, -40, 330]
    arb_lever: [170, 30, 330]
    droplink_end: [225, 25, 400]
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
  actuation:
    type: pushrod
    spring_rate: 58.139929389
  anti_roll_bar:
    droplink_on: rocker
    rate: 5114.97086436
vehicle:
  wheelbase: 1530
  cg_height: 282.939469189
  front_brake_fraction: 0.65
  front_drive_fraction: 0
  rack_travel_per_revolution: 90
packaging:
  tie_rod_inner.y: [35, 115]
  tie_rod_inner.z: [115, 215]
  lower_front_pivot.z: [80, 130]
  lower_rear_pivot.z: [87, 137]
