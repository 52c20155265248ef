# The paper's hand-tuned offset-caster layout (Mori, ch. 2 and 4.2): kingpin moved 20 mm
# rearward of the wheel centre; lower-arm body pivots lowered 5/10 mm and the inner
# tie-rod joint 6 mm against the zero-offset layout.
name: mori2014-offset
corner:
  hardpoints:            # mm, body frame: X outboard (left), Y rearward, Z up
    lower_rear_pivot:  [325, 190, -85]     # A_L
    lower_ball_joint:  [700, 10, -100]     # B_L
    lower_front_pivot: [325, -210, -105]   # C_L
    upper_rear_pivot:  [485, 205, 275]     # A_U
    upper_ball_joint:  [635, 55, 325]      # B_U
    upper_front_pivot: [410, -25, 305]     # C_U
    tie_rod_outer:     [685, 100, -25]     # K
    tie_rod_inner:     [365, 125, -29.5]   # S_B
    spindle_point:     [670, 0, -1.745]    # W'
    damper_body:       [525, 60, 520]      # E_U
    damper_arm:        [650, -10, -75]     # E_L
  spindle_length: 100    # SW
  static_toe: 0          # deg, toe-in positive
  static_camber: -1      # deg
  tire_radius: 285       # R_T, effective
  tire_diameter: 628     # D_T
