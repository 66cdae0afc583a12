scenario:
  name: bad
world:
  bounds_m: {min: [-5, -5, 0], max: [5, 5, 4]}
  obstacles:
    - {center_m: [0, 0], size_m: [1, 1, 1]}
start: {position_m: [-3, -3]}
goals:
  - {position_m: [3, 3]}
  - {position_m: [0.2, 0.1]}
