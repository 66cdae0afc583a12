# expect: energy.hover.figure_of_merit line 7
robot:
  name: m4
  mass_kg: 6.0
energy:
  hover:
    figure_of_merit: 1.4
