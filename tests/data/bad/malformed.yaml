# expect: - line 6
robot:
  name: m4
  mass_kg: 6.0
  ugv_size_m: [0.70, 0.35, 0.35
ground:
  cruise_speed_mps: 0.4
