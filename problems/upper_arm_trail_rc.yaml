# Example design problem: from the paper's offset layout, raise the roll centre to 90 mm
# and set the caster trail to exactly 15 mm, with bump steer kept near zero.  The upper-arm
# body pivots move in height, the upper ball joint fore-aft (it sets the caster trail), and
# the inner tie-rod joint in height (it sets the bump steer).
name: upper-arm-trail-rc
description: >
  Caster trail 15 mm (hard) and kinematic roll-centre height 90 mm at design position,
  toe change near zero over ±60 mm at rack 0, camber gain kept from the start layout.
start: mori2014_offset.yaml
design:
  upper_front_pivot.z: [260, 350]
  upper_rear_pivot.z:  [240, 330]
  upper_ball_joint.y:  [30, 80]
  tie_rod_inner.z:     [-60, 0]
grid:
  wheel_stroke: -60:60:10
  rack_stroke: [0, 25, 50]
targets:
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: 90, weight: 0.01}
  - {quantity: toe_change, rack: 0, target: 0, weight: 10}
  - {quantity: camber, rack: 0, target: {layout: mori2014_offset.yaml}, weight: 0.1}
constraints:
  - {quantity: caster_trail, stroke: 0, rack: 0, min: 15, max: 15}
  - {quantity: ground_camber, stroke: 60, rack: 50, max: 0}
solver: {tol: 1.0e-8, max_iter: 500}
