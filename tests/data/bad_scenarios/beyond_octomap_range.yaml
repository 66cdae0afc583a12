scenario:
  name: far_away
# A small world 2 km from the origin: OctoMap's 16-bit keys reach 1638.4 m at 5 cm.
world:
  bounds_m: {min: [2000, 0, 0], max: [2010, 10, 3]}
  obstacles:
    - {center_m: [2005, 5], size_m: [0.2, 6, 1]}
start: {position_m: [2001, 5]}
goals:
  - {position_m: [2009, 5]}
