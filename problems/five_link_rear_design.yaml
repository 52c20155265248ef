# Bump steer and camber gain of the five-link rear corner (problems/five_link_rear.yaml) by
# IPOPT: the toe link's inner joint and the links' body pivots move in their packaging box, the
# outer joints (the upright, the hub) stay.  Targets: no toe change over the wheel's travel,
# a camber gain of -0.015 deg/mm (about -1 deg of body camber per 70 mm of bump), the roll
# centre raised to 80 mm; the toe change held within ±0.2 deg.
name: five-link-rear-design
description: >
  Five-link rear: zero bump steer, a camber gain of -0.015 deg/mm and an 80 mm roll centre by
  moving the toe link's inner joint and the links' body pivots.
start: five_link_rear.yaml
design:                               # packaging box, mm
  tie_rod_inner.y:     [120, 180]
  tie_rod_inner.z:     [-80, 0]
  lower_front_pivot.z: [-160, -80]
  lower_rear_pivot.z:  [-150, -70]
  upper_front_pivot.z: [250, 330]
  upper_rear_pivot.z:  [240, 320]
grid:
  wheel_stroke: -60:60:10
  rack_stroke: [0]
targets:
  - {quantity: toe_change, rack: 0, target: 0, weight: 10}
  - {quantity: camber_gain, rack: 0, target: -0.015, weight: 1000}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: 80, weight: 0.001}
constraints:
  - {quantity: toe_change, rack: 0, min: -0.2, max: 0.2}
solver: {tol: 1.0e-9, max_iter: 500}
