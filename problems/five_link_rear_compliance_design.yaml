# Kinematics and compliance together on the five-link rear of a road car
# (five_link_rear_bushed.yaml, dwbopt's own construction): no bump steer, the start's camber
# curve, and a lateral-force compliance steer of 0.12 deg/kN of toe-in (towards understeer) on
# the outer wheel, with toe-in under braking and the contact patch's lateral compliance below
# 1.2 mm/kN.  The toe link's joints and the lower links' pivots move within their boxes; the
# toe link's and the front lower link's bushings may be between a third and three times as
# stiff as given.
name: five-link-rear-compliance-design
description: >
  Bump steer, camber and lateral-force compliance steer together on a road car's five-link rear
  (dwbopt's own example): hardpoints and bushing rates designed at once.
start: five_link_rear_bushed.yaml
design:
  tie_rod_inner:     {y: {within: 15}, z: {within: 10}}
  tie_rod_outer:     {y: {within: 15}, z: {within: 10}}
  lower_front_pivot: {y: {within: 15}, z: {within: 10}}
  lower_rear_pivot:  {y: {within: 15}, z: {within: 10}}
  bushings.lower_front_pivot.radial: [1200, 10500]
  bushings.lower_front_pivot.axial:  [250, 2100]
  bushings.tie_rod_inner.radial:     [1700, 15000]
  bushings.tie_rod_inner.axial:      [500, 4500]
grid:
  wheel_stroke: -60:60:20
  rack_stroke: [0]
targets:
  - {quantity: toe_change, target: 0, weight: 100, normalise: mean}
  - {quantity: camber, target: {layout: five_link_rear_bushed.yaml}, weight: 10, normalise: mean}
  - {quantity: lateral_compliance_steer, stroke: 0, target: 0.12, weight: 1000}
constraints:
  - {quantity: braking_compliance_steer, stroke: [-20, 0, 20], min: 0}
  - {quantity: lateral_compliance, min: 0, max: 1.2}
