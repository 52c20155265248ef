# Load cases for a mid-size road car's rear corner (dwbopt's own example, not a real car's
# data): 1550 kg, 54 % on the front axle, the rear taking 48 % of the lateral load transfer.
# The centre of gravity's height, the wheelbase and the brake split come from the layout's
# vehicle block (five_link_rear_bushed.yaml); the track from its geometry.  Accelerations in
# g: braking positive, lateral positive with this corner the outer wheel.
description: Road-car rear-corner load cases (dwbopt example)
vehicle:
  mass: 1550
  front_weight: 0.54
  front_lateral_transfer: 0.52
# The case named static is the reference of the elastic toe and camber changes in
# dwbopt analyze --cases: the layout's alignment is the car's at rest.
cases:
  static:        {vertical_g: 1.0}
  cornering_0g8: {lateral_g: 0.8}
  braking_0g8:   {longitudinal_g: 0.8}
  brake_in_turn: {longitudinal_g: 0.5, lateral_g: 0.5}
