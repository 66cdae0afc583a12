scenario:
  name: bad
world:
  bounds_m: {min: [-5, -5, 0], max: [5, 5, 4]}
  obstacles:
    - {type: cone, center_m: [0, 0], size_m: [1, 1, 1]}
start: {position_m: [-3, -3]}
goals:
  - {position_m: [3, 3]}
