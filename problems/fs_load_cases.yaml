# Load cases for a Formula Student car's front corner (dwbopt's own example, not a real car's
# data): 290 kg with the driver, 47 % on the front axle, the front taking 52 % of the lateral
# load transfer.  The centre of gravity's height, the wheelbase and the brake and drive split
# come from the layout's vehicle block (fs_pushrod_corner.yaml); the track from its geometry.
# Accelerations in g: braking positive, lateral positive with this corner the outer wheel.
description: Formula Student front-corner load cases (dwbopt example)
vehicle:
  mass: 290
  front_weight: 0.47
  front_lateral_transfer: 0.52
cases:
  bump_3g:      {vertical_g: 3.0}
  braking_1g6:  {longitudinal_g: 1.6}
  cornering_1g8: {lateral_g: 1.8}
  brake_and_turn: {longitudinal_g: 1.2, lateral_g: 1.2}
  acceleration: {longitudinal_g: -1.0}
  kerb_strike:  {at: contact_patch, force: [-1500, 0, 4500]}
# Sections for the margins (a typical FS choice, not a real car's): 4130 steel tubes, rod ends
# of 28 kN static rating on the pushrod and the tie rod.
members:
  default: {outer_diameter: 15.875, wall: 0.889, youngs_modulus: 205000, yield_strength: 460}
  pushrod: {outer_diameter: 19.05, wall: 1.245, youngs_modulus: 205000, yield_strength: 460,
            rod_end_rating: 28000}
  tie_rod: {outer_diameter: 15.875, wall: 1.245, youngs_modulus: 205000, yield_strength: 460,
            rod_end_rating: 28000}
