# expect: energy.hover.power_wat line 9
robot:
  name: m4
  mass_kg: 6.0
energy:
  hover:
    rotor_diameter_m: 0.24
    # a typo of power_w
    power_wat: 1200
