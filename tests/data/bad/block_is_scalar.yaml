# expect: ground line 5
robot:
  name: m4
  mass_kg: 6.0
ground: fast
