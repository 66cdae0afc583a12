# expect: air.cruise_speed_mps line 6
robot:
  name: m4
  mass_kg: 6.0
air:
  cruise_speed_mps: .nan
