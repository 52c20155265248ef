# The five-link rear corner of five_link_rear.yaml (a mid-size road car of dwbopt's own
# construction, not a real car) with the compliance a road car's rear has: rubber bushings at
# the links' body pivots and at the toe link's inner joint, a coil-over on the upright, and the
# rates of the kind such bushings have (not measured parts: constructed values, radial several
# times the axial).  The pivots' axes run along each link's neighbour's pivot line.
name: five-link-rear-bushed
corner:
  type: five_link
  hardpoints:
    lower_front_pivot: [330, -300, -120]
    lower_front_outer: [700, -40, -115]
    lower_rear_pivot:  [340, 300, -110]
    lower_rear_outer:  [705, 50, -120]
    upper_front_pivot: [430, -150, 290]
    upper_front_outer: [640, -20, 300]
    upper_rear_pivot:  [450, 200, 280]
    upper_rear_outer:  [645, 60, 300]
    tie_rod_inner:     [360, 150, -40]
    tie_rod_outer:     [690, 140, -35]
    spindle_point:     [680, 0, 0]
    damper_arm:        [640, 40, -60]      # on the upright
    damper_body:       [560, 80, 420]
  spindle_length: 90
  static_toe: 0.15
  static_camber: -1.5
  tire_radius: 300
  tire_diameter: 660
  actuation: {damper_on: upright, spring_rate: 45}
  compliance:
    bushings:          # N/mm
      lower_front_pivot: {radial: 3500, axial: 700, axis: [0, 1, 0]}
      lower_rear_pivot:  {radial: 3500, axial: 700, axis: [0, 1, 0]}
      upper_front_pivot: {radial: 2500, axial: 500, axis: [0, 1, 0]}
      upper_rear_pivot:  {radial: 2500, axial: 500, axis: [0, 1, 0]}
      tie_rod_inner:     {radial: 5000, axial: 1500, axis: [0, 1, 0]}
      damper_body:       {radial: 800, axial: 800, axis: [0, 0, 1]}
    members: {tie_rod: 30000}
description: Five-link rear corner with bushings (dwbopt construction), left corner and its mirror image
vehicle:
  axle: rear
  wheelbase: 2700
  cg_height: 520
  front_brake_fraction: 0.7
  front_drive_fraction: 0        # rear-wheel drive
