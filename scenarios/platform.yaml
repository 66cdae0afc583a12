# A 1.2 m high platform with a drivable 2.5 x 2.5 m top and no ramp: the last goal on top of it
# is reachable only by air; the robot lands on the platform and may drive there.
scenario:
  name: platform
  description: "goal on top of a 1.2 m platform (2.5 x 2.5 m top), reachable only by air"
  robot: m4

world:
  bounds_m: {min: [-5.0, -5.0, 0.0], max: [5.0, 5.0, 4.0]}
  ground_height_m: 0.0
  obstacles:
    - {name: box_a, center_m: [-1.5, -2.0], size_m: [0.8, 0.8, 0.8]}
  platforms:
    - {name: platform, center_m: [2.0, 0.5], size_m: [2.5, 2.5, 1.2]}

start:
  position_m: [-3.5, -3.5]

goals:
  - {name: wp1_ground, position_m: [-1.0, 2.0]}
  - {name: wp2_on_platform, position_m: [1.6, 0.2]}    # z = 1.2 (platform top)
  - {name: wp3_on_platform, position_m: [2.6, 1.1]}    # reachable by driving on the top
