# Point 10 of the Pareto front of mori2014_pareto.yaml: bump_steer 0.176762, camber 2.15645 (ε 2.15645)
name: mori2014-pareto-point-10
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -80.268673372]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -111.51234471]
    upper_rear_pivot: [485, 205, 295.000002946]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 284.999997192]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 104.999998973, -31.101892089]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
