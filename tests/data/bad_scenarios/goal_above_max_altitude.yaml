scenario:
  name: bad
world:
  bounds_m: {min: [-5, -5, 0], max: [5, 5, 8]}
start: {position_m: [-3, -3]}
goals:
  - {position_m: [3, 3]}
  # 6 m up: the M4 profile's air.max_altitude is 3.5 m.
  - {position_m: [1, 1, 6]}
