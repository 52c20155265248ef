# A Formula Student car of dwbopt's own construction (not a real car): the pushrod front axle of
# fs_pushrod_corner.yaml and the pushrod rear of fs_rear_corner.yaml, 1530 mm apart.  The masses
# are a typical FS car's with its driver: 215 kg sprung with its centre of gravity 290 mm up and
# 47 % of the wheelbase behind the front axle, 11 kg unsprung at each front corner and 12 kg at
# each rear one; 13-inch tyres of about 120 N/mm.  Rear-wheel drive, 65 % of the braking at the
# front.  The tyres' cornering and camber stiffnesses are of an FS slick's order (dwbopt's own
# round numbers, for the understeer gradient's parts).
name: fs-car
description: Formula Student car, pushrod front and rear with anti-roll bars (dwbopt example)
car:
  front: fs_pushrod_corner.yaml
  rear: fs_rear_corner.yaml
  wheelbase: 1530               # mm
  masses:
    sprung: 215                 # kg
    cg_height: 290              # mm above the ground
    cg_to_front_axle: 720       # mm behind the front axle line
    unsprung_front: 11          # kg per corner, at the wheel centre
    unsprung_rear: 12
  tyre_rate: {front: 120, rear: 120}    # N/mm, one tyre
  front_brake_fraction: 0.65
  front_drive_fraction: 0.0
  tyres:                        # one tyre at its static load, N/deg (a 13-inch FS slick's order)
    cornering_stiffness: {front: 450, rear: 500}
    camber_stiffness: {front: 40, rear: 40}
states:                         # dwbopt analyze's default car states (every combination)
  heave: [-20, 0, 20]           # mm, bump positive
  pitch: [-1, 0, 1]             # deg, nose down positive
  roll: -2:2:1                  # deg, left side up positive
  rack: [-20, 0, 20]            # mm
