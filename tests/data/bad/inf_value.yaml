# expect: energy.hover.power_w line 7
robot:
  name: m4
  mass_kg: 6.0
energy:
  hover:
    power_w: .inf
