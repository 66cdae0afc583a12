# An open 20 x 20 m field with scattered obstacles: every goal is reachable by ground, so the
# energy-optimal plan never flies.
scenario:
  name: open_field
  description: "20 x 20 m field, scattered boxes and poles, ground-only goals"
  robot: m4

world:
  bounds_m: {min: [-10.0, -10.0, 0.0], max: [10.0, 10.0, 4.0]}
  ground_height_m: 0.0
  obstacles:
    - {name: rock_a, center_m: [-4.0, 2.0], size_m: [1.2, 0.8, 0.6], yaw_rad: 0.4}
    - {name: rock_b, center_m: [3.0, -3.0], size_m: [1.0, 1.0, 0.4]}
    - {name: rock_c, center_m: [5.5, 4.5], size_m: [2.0, 0.5, 0.8], yaw_rad: -0.7}
    - {name: tree_a, type: cylinder, center_m: [0.0, 5.0], radius_m: 0.25, height_m: 3.5}
    - {name: tree_b, type: cylinder, center_m: [-6.0, -5.0], radius_m: 0.3, height_m: 3.5}
    - {name: tree_c, type: cylinder, center_m: [1.5, 0.5], radius_m: 0.2, height_m: 3.0}

start:
  position_m: [-8.0, -8.0]
  yaw_rad: 0.0

goals:
  - {name: wp1, position_m: [6.0, -6.0]}
  - {name: wp2, position_m: [7.0, 7.0]}
  - {name: wp3, position_m: [-7.0, 6.0]}
