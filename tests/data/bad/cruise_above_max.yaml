# expect: ground.cruise_speed_mps line 6
robot:
  name: m4
  mass_kg: 6.0
ground:
  cruise_speed_mps: 0.9
  max_speed_mps: 0.5
