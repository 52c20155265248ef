# Point 7 of the Pareto front of mori2014_pareto.yaml: bump_steer 0.247233, camber 0.105003 (ε 0.105003)
name: mori2014-pareto-point-7
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -82.829382992]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -111.072610019]
    upper_rear_pivot: [485, 205, 295.000002947]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 290.722921297]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 104.99999897, -30.983121416]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
