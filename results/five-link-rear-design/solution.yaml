# Solved by dwbopt from five_link_rear_design.yaml: solved: optimal to the requested tolerance
name: five-link-rear-design
description: solved by dwbopt from five_link_rear_design.yaml
corner:
  type: five_link
  hardpoints:
    lower_rear_pivot: [340, 300, -114.821359]
    lower_rear_outer: [705, 50, -120]
    lower_front_pivot: [330, -300, -80]
    lower_front_outer: [700, -40, -115]
    upper_rear_pivot: [450, 200, 287.573198]
    upper_rear_outer: [645, 60, 300]
    upper_front_pivot: [430, -150, 285.641349]
    upper_front_outer: [640, -20, 300]
    tie_rod_outer: [690, 140, -35]
    tie_rod_inner: [360, 120.000001, -24.583985]
    spindle_point: [680, 0, 0]
  spindle_length: 90
  static_toe: 0.15
  static_camber: -1.5
  tire_radius: 300
  tire_diameter: 660
  actuation:
    damper_on: upright
vehicle:
  wheelbase: 2700
  cg_height: 520
  front_brake_fraction: 0.7
  front_drive_fraction: 0
  axle: rear
packaging:
  tie_rod_inner.y: [120, 180]
  tie_rod_inner.z: [-80, 0]
  lower_front_pivot.z: [-160, -80]
  lower_rear_pivot.z: [-150, -70]
  upper_front_pivot.z: [250, 330]
  upper_rear_pivot.z: [240, 320]
