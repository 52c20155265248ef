# Point 2 of the Pareto front of mori2014_pareto.yaml: bump_steer 0.391297, camber 0.000681782 (ε 0.000681772)
name: mori2014-pareto-point-2
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -74.652797968]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -102.78855685]
    upper_rear_pivot: [485, 205, 295.000002943]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 299.343211671]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 104.999998981, -23.438745491]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
