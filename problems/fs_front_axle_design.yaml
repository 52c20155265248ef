# Design the Formula Student front axle (fs_front_axle.yaml) for the axle's own targets, all
# at once: 40 % Ackermann at full lock (and at least 30 % half way), 20 % anti-dive, the outer
# wheel's roll camber of 0.6 deg per degree of roll, and no bump steer; the steering ratio kept
# between 4 and 7.
name: fs-front-axle-design
description: >
  Ackermann, anti-dive and roll camber together on a Formula Student front axle (dwbopt's own
  example): the steering arm, the inner tie-rod joint and the arms' body pivots move within
  their packaging boxes.
start: fs_front_axle.yaml
design:
  tie_rod_outer:     {x: {within: 40}, y: {within: 30}, z: {within: 15}}
  tie_rod_inner:     {y: {within: 30}, z: {within: 15}}
  lower_front_pivot: {z: {within: 15}}
  lower_rear_pivot:  {z: {within: 15}}
  upper_front_pivot: {x: {within: 40}, z: {within: 25}}
  upper_rear_pivot:  {x: {within: 40}, z: {within: 25}}
grid:
  wheel_stroke: -30:30:10
  rack_stroke: [-30, -15, 0, 15, 30]
  roll: [1, 2]            # degrees of body roll towards the corner (it is the outer wheel)
targets:
  - {quantity: ackermann, target: 40, stroke: 0, rack: [-30, 30], normalise: mean}
  - {quantity: anti_dive, target: 20, stroke: 0, rack: 0, weight: 0.1}
  - {quantity: roll_camber, target: 0.6, roll: [1, 2], weight: 100, normalise: mean}
  - {quantity: toe_change, target: 0, rack: 0, weight: 100, normalise: mean}
constraints:
  - {quantity: ackermann, stroke: 0, rack: [-15, 15], min: 30}
  - {quantity: steering_ratio, stroke: 0, rack: 0, min: 4, max: 7}
  - {quantity: caster_trail, stroke: 0, rack: 0, min: 0}
