# A warehouse: five shelf rows (2.5 m high, 0.8 m deep) with 1.2 m aisles, pallets and barrels
# in the open bay, and an overhead conveyor above the drivable height band (not a ground
# obstacle, but one for flight). Aisles are wide enough for the 0.35 m wide UGV with
# inflation (centre line 0.6 m from the shelves, inscribed radius 0.175 m).
scenario:
  name: warehouse
  description: "shelves with 1.2 m aisles, clutter, overhead conveyor"
  robot: m4

world:
  bounds_m: {min: [-10.0, -8.0, 0.0], max: [10.0, 8.0, 5.0]}
  ground_height_m: 0.0
  obstacles:
    - {name: wall_south, center_m: [0.0, -7.95], size_m: [20.0, 0.1, 4.0]}
    - {name: wall_north, center_m: [0.0, 7.95], size_m: [20.0, 0.1, 4.0]}
    - {name: wall_west, center_m: [-9.95, 0.0], size_m: [0.1, 15.8, 4.0]}
    - {name: wall_east, center_m: [9.95, 0.0], size_m: [0.1, 15.8, 4.0]}
    # Shelf rows along x (x in [-7, 1]), centres 2.0 m apart: aisles 1.2 m wide.
    - {name: shelf_1, center_m: [-3.0, -5.0], size_m: [8.0, 0.8, 2.5]}
    - {name: shelf_2, center_m: [-3.0, -3.0], size_m: [8.0, 0.8, 2.5]}
    - {name: shelf_3, center_m: [-3.0, -1.0], size_m: [8.0, 0.8, 2.5]}
    - {name: shelf_4, center_m: [-3.0, 1.0], size_m: [8.0, 0.8, 2.5]}
    - {name: shelf_5, center_m: [-3.0, 3.0], size_m: [8.0, 0.8, 2.5]}
    # Clutter in the open bay.
    - {name: pallet_a, center_m: [4.0, -4.0], size_m: [1.2, 1.0, 0.15]}
    - {name: pallet_b, center_m: [5.5, 2.0], size_m: [1.2, 1.0, 1.2], yaw_rad: 0.5}
    - {name: pallet_c, center_m: [3.0, 5.0], size_m: [1.2, 1.0, 0.9], yaw_rad: -0.3}
    - {name: barrel_a, type: cylinder, center_m: [6.5, -1.5], radius_m: 0.3, height_m: 0.9}
    - {name: barrel_b, type: cylinder, center_m: [7.2, -1.0], radius_m: 0.3, height_m: 0.9}
    - {name: barrel_c, type: cylinder, center_m: [3.5, 0.5], radius_m: 0.3, height_m: 0.9}
    # Overhead conveyor across the bay, 2.2 m above the floor.
    - {name: conveyor, center_m: [5.0, 0.0], size_m: [0.6, 12.0, 0.3], base_m: 2.2}

start:
  position_m: [8.0, -6.5]
  yaw_rad: 3.1416

goals:
  - {name: aisle_2, position_m: [-5.0, -4.0]}
  - {name: aisle_4, position_m: [-1.0, 0.0]}
  - {name: north_bay, position_m: [-6.0, 6.0]}
  - {name: back_to_dock, position_m: [8.0, 6.0]}
