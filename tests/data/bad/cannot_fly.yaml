# expect: robot.max_thrust_per_rotor_kgf line 5
robot:
  name: m4
  mass_kg: 6.0
  max_thrust_per_rotor_kgf: 1.0
