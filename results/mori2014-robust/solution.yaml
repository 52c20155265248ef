# Solved by dwbopt from mori2014_robust.yaml: solved: optimal to the requested tolerance
name: mori2014-robust
description: solved by dwbopt from mori2014_robust.yaml
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -70.140243]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -96.48004]
    upper_rear_pivot: [485, 205, 291.814807]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 299.985821]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 105, -19.741292]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
packaging:
  lower_rear_pivot.z: [-110, -60]
  lower_front_pivot.z: [-130, -70]
  tie_rod_inner.z: [-50, 0]
  tie_rod_inner.y: [105, 145]
  upper_front_pivot.z: [285, 325]
  upper_rear_pivot.z: [255, 295]
