# A valid scenario whose point cloud file is malformed: `morphnav map` must exit 2.
scenario:
  name: bad_cloud
world:
  bounds_m: {min: [-2, -2, 0], max: [2, 2, 2]}
  point_cloud: ../point_clouds/bad_truncated_binary.ply
start: {position_m: [-1, -1]}
goals:
  - {position_m: [1, 1]}
