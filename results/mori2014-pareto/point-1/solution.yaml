# Point 1 of the Pareto front of mori2014_pareto.yaml: bump_steer 2.3161, camber 0.000248968 (ε 0.000248958)
name: mori2014-pareto-point-1
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -78.537570414]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -110.545428399]
    upper_rear_pivot: [485, 205, 289.911717913]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 296.542814744]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 104.99999897, -29.852959408]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
