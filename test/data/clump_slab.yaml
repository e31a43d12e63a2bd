# A slab clump of 3 x 2 overlapping spheres dropped flat onto a floor, with a free sphere beside it.
duration_s: 1.0
output_interval_s: 0.1
material: {restitution: 0.2}
walls:
  - {type: plane, name: floor, point_m: [0, 0, 0], normal: [0, 0, 1]}
particles:
  - {id: 100, radius_m: 0.3, position_m: [2.0, 0, 0.35]}
clumps:
  - id: 7
    position_m: [0, 0, 0.35]
    orientation_wxyz: [1, 0, 0, 0]
    velocity_mps: [0, 0, -0.1]
    members:
      - {id: 1, offset_m: [-0.4, -0.2, 0], radius_m: 0.3}
      - {id: 2, offset_m: [0, -0.2, 0], radius_m: 0.3}
      - {id: 3, offset_m: [0.4, -0.2, 0], radius_m: 0.3}
      - {id: 4, offset_m: [-0.4, 0.2, 0], radius_m: 0.3}
      - {id: 5, offset_m: [0, 0.2, 0], radius_m: 0.3}
      - {id: 6, offset_m: [0.4, 0.2, 0], radius_m: 0.3}
