# The FS car of fs_car_design.yaml with its anti-roll bars as they are and only the springs
# free: a soft ride (2.6 Hz front, 2.8 Hz rear) against a 0.6 deg/g roll gradient, both axles'
# bump steer and camber and the load-transfer split.  The springs set both the ride and most
# of the roll stiffness, so the goals conflict; the front between them (dwbopt pareto) says
# what each Hz of ride costs in roll.
name: fs-car-ride-roll
description: >
  Ride frequencies against roll gradient, lateral load transfer distribution and both axles'
  kinematics on a Formula Student car (dwbopt's own example).
car: fs_car.yaml
front: fs_car_front_design.yaml
rear: fs_car_rear_design.yaml
design:
  front.spring_rate: [20, 120]
  rear.spring_rate:  [20, 120]
targets:
  - {quantity: roll_gradient, target: 0.6, weight: 100}
  - {quantity: lltd_front, target: 52, weight: 1}
  - {quantity: front_ride_frequency, target: 2.6, weight: 100, group: ride}
  - {quantity: rear_ride_frequency, target: 2.8, weight: 100, group: ride}
constraints:
  - {quantity: front_roll_centre_height, min: 25, max: 40}
  - {quantity: rear_roll_centre_height, min: 35, max: 55}
pareto: {between: [main, ride], points: 7}
