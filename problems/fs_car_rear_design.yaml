# The rear axle's part of the car design fs_car_design.yaml (it also solves on its own): no bump
# steer and the start's camber curve over ±30 mm of wheel travel, the toe link's chassis joint
# and the lower wishbone's inner pivots free in their boxes.
name: fs-car-rear-design
description: >
  The FS car's rear axle: bump steer out and camber held, with the lower pivots' heights and
  the toe link's chassis joint free (dwbopt's own example).
start: fs_rear_corner.yaml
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
  - {quantity: camber, target: {layout: fs_rear_corner.yaml}, weight: 10}
solver: {tol: 1.0e-9}
