# Solved by dwbopt from five_link_rear_compliance_design.yaml: solved: optimal to the requested tolerance
name: five-link-rear-compliance-design
description: solved by dwbopt from five_link_rear_compliance_design.yaml
corner:
  type: five_link
  hardpoints:
    lower_rear_pivot: [340, 314.999965, -120]
    lower_rear_outer: [705, 50, -120]
    lower_front_pivot: [330, -285.000007, -110]
    lower_front_outer: [700, -40, -115]
    upper_rear_pivot: [450, 200, 280]
    upper_rear_outer: [645, 60, 300]
    upper_front_pivot: [430, -150, 290]
    upper_front_outer: [640, -20, 300]
    tie_rod_outer: [690, 155, -45]
    tie_rod_inner: [360, 135.000003, -46.877352]
    spindle_point: [680, 0, 0]
    damper_body: [560, 80, 420]
    damper_arm: [640, 40, -60]
  spindle_length: 90
  static_toe: 0.15
  static_camber: -1.5
  tire_radius: 300
  tire_diameter: 660
  actuation:
    damper_on: upright
    spring_rate: 45
  compliance:
    bushings:
      lower_front_pivot:
        radial: 10040.907094695
        axial: 2056.034156681
        axis: [0, 1, 0]
      lower_rear_pivot:
        radial: 3500
        axial: 700
        axis: [0, 1, 0]
      upper_front_pivot:
        radial: 2500
        axial: 500
        axis: [0, 1, 0]
      upper_rear_pivot:
        radial: 2500
        axial: 500
        axis: [0, 1, 0]
      tie_rod_inner:
        radial: 6590.874447817
        axial: 2495.585199588
        axis: [0, 1, 0]
      damper_body:
        radial: 800
        axial: 800
        axis: [0, 0, 1]
    members:
      tie_rod: 30000
vehicle:
  wheelbase: 2700
  cg_height: 520
  front_brake_fraction: 0.7
  front_drive_fraction: 0
  axle: rear
packaging:
  tie_rod_inner.y: [135, 165]
  tie_rod_inner.z: [-50, -30]
  tie_rod_outer.y: [125, 155]
  tie_rod_outer.z: [-45, -25]
  lower_front_pivot.y: [-315, -285]
  lower_front_pivot.z: [-130, -110]
  lower_rear_pivot.y: [285, 315]
  lower_rear_pivot.z: [-120, -100]
  bushings.lower_front_pivot.radial: [1200, 10500]
  bushings.lower_front_pivot.axial: [250, 2100]
  bushings.tie_rod_inner.radial: [1700, 15000]
  bushings.tie_rod_inner.axial: [500, 4500]
