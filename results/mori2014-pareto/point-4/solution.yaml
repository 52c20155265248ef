# Point 4 of the Pareto front of mori2014_pareto.yaml: bump_steer 0.270533, camber 0.00511288 (ε 0.00511287)
name: mori2014-pareto-point-4
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -82.581108459]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -109.677667128]
    upper_rear_pivot: [485, 205, 295.000002947]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 292.915608961]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 104.99999897, -30.04371952]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
