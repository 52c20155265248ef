# Point 3 of the Pareto front of mori2014_pareto.yaml: bump_steer 0.282838, camber 0.00186704 (ε 0.00186703)
name: mori2014-pareto-point-3
corner:
  hardpoints:
    lower_rear_pivot: [325, 190, -80.872522279]
    lower_ball_joint: [700, 10, -100]
    lower_front_pivot: [325, -210, -106.865272946]
    upper_rear_pivot: [485, 205, 295.000002947]
    upper_ball_joint: [635, 55, 325]
    upper_front_pivot: [410, -25, 295.029262066]
    tie_rod_outer: [685, 100, -25]
    tie_rod_inner: [365, 104.999998969, -28.076409853]
    spindle_point: [670, 0, -1.745]
    damper_body: [525, 60, 520]
    damper_arm: [650, -10, -75]
  spindle_length: 100
  static_toe: 0
  static_camber: -1
  tire_radius: 285
  tire_diameter: 628
