# A scenario with no solids whose obstacles come from a recorded cloud (3 points).
scenario:
  name: with_cloud
world:
  bounds_m: {min: [-5, -5, 0], max: [5, 5, 4]}
  point_cloud: ../point_clouds/good_binary.pcd
start: {position_m: [-3, -3]}
goals:
  - {position_m: [3, 3]}
