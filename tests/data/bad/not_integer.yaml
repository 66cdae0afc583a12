# expect: battery.cells line 6
robot:
  name: m4
  mass_kg: 6.0
battery:
  cells: 6.5
