# A 1 m wall splits the field; its only ground opening is a 1.5 m gap far away at one end.
# Driving around is ~36 m (~2 kJ with the default M4 powers), hopping over is ~3 m of flight
# plus two morphs (~4 kJ at 1139 W hover): the ground detour wins with the default profile,
# and the hop wins once hover power drops below ~450 W. The trade-off decides.
scenario:
  name: gap_detour
  description: "long ground detour through a far gap versus a short hop over a 1 m wall"
  robot: m4

world:
  bounds_m: {min: [-15.0, -5.0, 0.0], max: [15.0, 5.0, 4.0]}
  ground_height_m: 0.0
  obstacles:
    # Wall along y = 0 from x = -15 to x = 13.5; the gap is x in [13.5, 15].
    - {name: wall, center_m: [-0.75, 0.0], size_m: [28.5, 0.2, 1.0]}

start:
  position_m: [-3.0, -1.5]
  yaw_rad: 1.571

goals:
  - {name: across_the_wall, position_m: [-3.0, 1.5]}
