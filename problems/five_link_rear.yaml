# A five-link rear corner of a mid-size road car, of dwbopt's own construction (not a real
# car, and not from a published drawing): two lower and two upper links whose pairs converge
# near the wheel, and a toe link (the tie rod with the rack held).  The pairs' virtual ball
# joints sit about 770 mm and 700 mm from the centreline, which gives a virtual kingpin of about
# 9 deg inclination and 1.6 deg caster.  Wheel: 660 mm tyre, 300 mm loaded radius.
name: five-link-rear
corner:
  type: five_link
  hardpoints:
    lower_front_pivot: [330, -300, -120]
    lower_front_outer: [700, -40, -115]
    lower_rear_pivot:  [340, 300, -110]
    lower_rear_outer:  [705, 50, -120]
    upper_front_pivot: [430, -150, 290]
    upper_front_outer: [640, -20, 300]
    upper_rear_pivot:  [450, 200, 280]
    upper_rear_outer:  [645, 60, 300]
    tie_rod_inner:     [360, 150, -40]
    tie_rod_outer:     [690, 140, -35]
    spindle_point:     [680, 0, 0]
  spindle_length: 90
  static_toe: 0.15
  static_camber: -1.5
  tire_radius: 300
  tire_diameter: 660
description: Five-link rear corner (dwbopt construction), left corner and its mirror image
vehicle:
  axle: rear
  wheelbase: 2700
  cg_height: 520
  front_brake_fraction: 0.7
  front_drive_fraction: 0        # rear-wheel drive
