scenario:
  name: bad
world:
  bounds_m: {min: [-5, -5, 0], max: [5, 5, 4]}
start: {position_m: [-3, -3]}
goals: []
