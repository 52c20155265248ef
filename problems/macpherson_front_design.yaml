# The MacPherson front corner (problems/macpherson_front.yaml) redesigned by IPOPT: its roll
# centre lowered from about 200 mm to 90 mm (the lower arm's body pivots), its bump steer taken
# out (the inner tie-rod joint) and 20 mm of caster trail given to it (the top mount moved
# rearward), with the toe change held within ±0.2 deg and some camber gain kept.
name: macpherson-front-design
description: >
  MacPherson front: a 90 mm roll centre, no bump steer and 20 mm of caster trail, by moving the
  lower arm's body pivots, the inner tie-rod joint and the strut's top mount.
start: macpherson_front.yaml
design:                               # packaging box, mm
  lower_front_pivot.z: [150, 260]
  lower_rear_pivot.z:  [150, 260]
  tie_rod_inner.y:     [120, 180]
  tie_rod_inner.z:     [200, 320]
  strut_top.y:         [40, 110]
grid:
  wheel_stroke: -60:60:10
  rack_stroke: [0]
targets:
  - {quantity: toe_change, rack: 0, target: 0, weight: 10}
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: 90, weight: 0.001}
  - {quantity: caster_trail, stroke: 0, rack: 0, target: 20, weight: 0.01}
constraints:
  - {quantity: toe_change, rack: 0, min: -0.2, max: 0.2}
  - {quantity: camber_gain, stroke: 0, rack: 0, max: -0.01}
solver: {tol: 1.0e-9, max_iter: 500}
