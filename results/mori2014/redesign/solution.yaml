# Solved by dwbopt from mori2014_offset_redesign.yaml: solved: optimal to the requested tolerance
name: mori2014-offset-redesign
description: solved by dwbopt from mori2014_offset_redesign.yaml
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -75.396708]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -104.234316]
    upper_rear_pivot: [485, 205, 295]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 298.136318]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 105, -24.383675]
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
