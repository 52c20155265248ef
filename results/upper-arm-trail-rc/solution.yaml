# Solved by dwbopt from upper_arm_trail_rc.yaml: solved: optimal to the requested tolerance
name: upper-arm-trail-rc
description: solved by dwbopt from upper_arm_trail_rc.yaml
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -85]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -105]
    upper_rear_pivot: [485, 205, 298.961482]
    upper_ball_joint: [635, 67.445986, 325]
    upper_front_pivot: [410, -25, 267.006398]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 125, -32.618742]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
packaging:
  upper_front_pivot.z: [260, 350]
  upper_rear_pivot.z: [240, 330]
  upper_ball_joint.y: [30, 80]
  tie_rod_inner.z: [-60, 0]
