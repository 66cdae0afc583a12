# The paper's experiment (Sihite et al., CAST Arena): an indoor arena with a walled enclosure
# that has no ground opening. Waypoint 1 is reachable by ground outside the enclosure,
# waypoint 2 lies inside it (the robot must fly over the 1 m wall), and waypoint 3 lies inside
# too, reachable by ground from waypoint 2.
scenario:
  name: cast_arena
  description: "10 x 10 x 4 m arena, 1 m high enclosure (3.5 x 3.5 m inside), three waypoints"
  robot: m4

world:
  bounds_m: {min: [-5.0, -5.0, 0.0], max: [5.0, 5.0, 4.0]}
  ground_height_m: 0.0
  obstacles:
    # Arena walls (netting), 3 m high.
    - {name: arena_south, center_m: [0.0, -4.95], size_m: [10.0, 0.1, 3.0]}
    - {name: arena_north, center_m: [0.0, 4.95], size_m: [10.0, 0.1, 3.0]}
    - {name: arena_west, center_m: [-4.95, 0.0], size_m: [0.1, 9.8, 3.0]}
    - {name: arena_east, center_m: [4.95, 0.0], size_m: [0.1, 9.8, 3.0]}
    # Enclosure: interior x in [0.5, 4.0], y in [-1.75, 1.75]; walls 0.1 m thick, 1.0 m high.
    - {name: enclosure_west, center_m: [0.45, 0.0], size_m: [0.1, 3.7, 1.0]}
    - {name: enclosure_east, center_m: [4.05, 0.0], size_m: [0.1, 3.7, 1.0]}
    - {name: enclosure_south, center_m: [2.25, -1.8], size_m: [3.5, 0.1, 1.0]}
    - {name: enclosure_north, center_m: [2.25, 1.8], size_m: [3.5, 0.1, 1.0]}
    # Clutter outside the enclosure.
    - {name: crate, center_m: [-2.0, -1.0], size_m: [0.6, 0.6, 0.5], yaw_rad: 0.3}
    - {name: pillar, type: cylinder, center_m: [-1.0, 3.2], radius_m: 0.15, height_m: 3.0}

start:
  position_m: [-3.5, -3.5]
  yaw_rad: 0.785

goals:
  - {name: wp1_outside, position_m: [-2.5, 2.0]}
  - {name: wp2_inside, position_m: [1.5, 1.0]}
  - {name: wp3_inside, position_m: [3.2, -1.0]}
