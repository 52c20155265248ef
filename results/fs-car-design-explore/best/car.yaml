# Solved by dwbopt from problems/fs_car_design.yaml: solved: optimal to the requested tolerance
name: fs-car-design
description: Formula Student car, pushrod front and rear with anti-roll bars (dwbopt example)
car:
  front: front.yaml
  rear: rear.yaml
  wheelbase: 1530
  masses:
    sprung: 215
    cg_height: 290
    cg_to_front_axle: 720
    unsprung_front: 11
    unsprung_rear: 12
  tyre_rate:
    front: 120
    rear: 120
  front_brake_fraction: 0.65
  front_drive_fraction: 0
  tyres:
    cornering_stiffness:
      front: 450
      rear: 500
    camber_stiffness:
      front: 40
      rear: 40
