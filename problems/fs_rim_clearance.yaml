# Clear the rim: fs_rim_corner.yaml's tie rod runs into the rim at full lock.  Move the steering
# arm's ball joint and the inner tie-rod joint within their boxes so that the tie rod keeps
# 3 mm from the rim's barrel over the whole motion (every stroke and rack stroke), with the
# same steering (the start's steer angles) and no bump steer; and nothing else may interfere.
name: fs-rim-clearance
description: >
  Tie rod clear of the rim over bump and lock on a Formula Student front corner (dwbopt's own
  example), its steering and bump steer kept.
start: fs_rim_corner.yaml
design:
  tie_rod_outer: {x: {within: 20}, y: {within: 15}, z: {within: 15}}
  tie_rod_inner: {y: {within: 15}, z: {within: 15}}
grid:
  wheel_stroke: -30:30:10
  rack_stroke: -30:30:15
targets:
  - {quantity: toe_change, target: 0, rack: 0, weight: 100, normalise: mean}
  - {quantity: steer_angle, stroke: 0, target: {layout: fs_rim_corner.yaml}, weight: 1, normalise: mean}
constraints:
  - {quantity: clearance.tie_rod.rim, min: 3}
  - {quantity: clearance.min, min: 0}
