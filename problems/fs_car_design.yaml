# The FS car of fs_car.yaml designed as a car: both axles' bump steer out and camber curves held
# (fs_car_front_design.yaml, fs_car_rear_design.yaml), and at once the car's roll centres in
# their bands, a 0.8 deg/g roll gradient, 52 % of the lateral load transfer at the front and
# ride frequencies of 3.0 Hz front and 3.3 Hz rear, with the springs and the bars free.
name: fs-car-design
description: >
  Roll centres, roll gradient, lateral load transfer distribution and ride frequencies of a
  Formula Student car with both axles' bump steer and camber (dwbopt's own example).
car: fs_car.yaml
front: fs_car_front_design.yaml
rear: fs_car_rear_design.yaml
design:                              # the car's rates, beside the axles' free coordinates
  front.spring_rate: [20, 120]       # N/mm
  rear.spring_rate:  [20, 120]
  front.bar_rate: [1000, 30000]      # N·mm per degree of twist
  rear.bar_rate:  [1000, 30000]
targets:
  - {quantity: roll_gradient, target: 0.8, weight: 100}
  - {quantity: lltd_front, target: 52, weight: 1}
  - {quantity: front_ride_frequency, target: 3.0, weight: 100}
  - {quantity: rear_ride_frequency, target: 3.3, weight: 100}
constraints:
  - {quantity: front_roll_centre_height, min: 25, max: 40}
  - {quantity: rear_roll_centre_height, min: 35, max: 55}
  - {quantity: roll_axis_inclination, min: 0}
