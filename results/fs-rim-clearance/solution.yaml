# Solved by dwbopt from fs_rim_clearance.yaml: solved: optimal to the requested tolerance
name: fs-rim-clearance
description: solved by dwbopt from fs_rim_clearance.yaml
corner:
  hardpoints:
    lower_rear_pivot: [235, 200, 112]
    lower_ball_joint: [560, 5, 125]
    lower_front_pivot: [230, -180, 105]
    upper_rear_pivot: [290, 180, 296]
    upper_ball_joint: [545, 20, 385]
    upper_front_pivot: [285, -150, 300]
    tie_rod_outer: [575, 95.359864, 180]
    tie_rod_inner: [225, 90, 145]
    damper_body: [270, 40, 520]
    damper_arm: [500, 10, 140]
  wheel_centre: [605, 0, 250]
  static_toe: 0
  static_camber: -1.5
  tire_radius: 250
  tire_diameter: 520
  envelopes:
    members:
      damper: 45
      lower_front_leg: 20
      lower_rear_leg: 20
      tie_rod: 18
      upper_front_leg: 20
      upper_rear_leg: 20
    rim:
      inner_diameter: 300
      width: 180
      offset: 0
    caliper:
      a: [590, -95, 300]
      b: [590, -20, 345]
      diameter: 45
    chassis:
    - name: lower_rail
      tube:
      - [215, -400, 90]
      - [215, 400, 90]
      diameter: 25
    - name: floor
      plane:
        point: [0, 0, 40]
        normal: [0, 0, 1]
vehicle:
  wheelbase: 1530
  cg_height: 280
  front_brake_fraction: 0.65
  front_drive_fraction: 0
  rack_travel_per_revolution: 90
packaging:
  tie_rod_outer.x: [575, 615]
  tie_rod_outer.y: [85, 115]
  tie_rod_outer.z: [150, 180]
  tie_rod_inner.y: [90, 120]
  tie_rod_inner.z: [145, 175]
