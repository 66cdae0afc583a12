# expect: robot.ugv_size_m line 5
robot:
  name: m4
  mass_kg: 6.0
  ugv_size_m: [0.70, 0.35]
