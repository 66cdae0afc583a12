# expect: ground.max_speed_mps line 7
robot:
  name: m4
  mass_kg: 6.0
ground:
  max_speed_mps: 0.5
  max_speed_mps: 0.8
