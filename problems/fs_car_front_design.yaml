# The front axle's part of the car design fs_car_design.yaml (it also solves on its own): no
# bump steer and the start's camber curve over ±30 mm of wheel travel, the tie rod's inner joint
# and the lower wishbone's inner pivots free in their boxes (the pivots' heights set the roll
# centre, the tie rod the roll steer).
name: fs-car-front-design
description: >
  The FS car's front axle: bump steer out and camber held, with the lower pivots' heights and
  the inner tie-rod joint free (dwbopt's own example).
start: fs_pushrod_corner.yaml
design:
  tie_rod_inner:     {y: {within: 40}, z: {within: 50}}
  lower_front_pivot: {z: {within: 25}}
  lower_rear_pivot:  {z: {within: 25}}
grid:
  wheel_stroke: -30:30:10
  rack_stroke: 0
normalise: mean
targets:
  - {quantity: toe_change, target: 0, weight: 100}
  - {quantity: camber, target: {layout: fs_pushrod_corner.yaml}, weight: 10}
solver: {tol: 1.0e-9}
