# expect: robot.mass_kg line 4
robot:
  name: m4
  mass_kg: -6.0
