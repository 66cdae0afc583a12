# expect: robot.mass_kg line 3
robot:
  name: m4
  wheel_diameter_m: 0.25
