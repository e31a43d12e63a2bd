# Two 1 x 2 slab clumps (members R = 0.3 m, 0.4 m apart) side by side in water near their draft, frozen together at
# their two pairs of touching members (r_B = 0.15 m). The first is thrown up at 0.2 m/s: the bonds
# drag the second along, the raft bobs as one. A kinematic sphere held high above is the hammer
# (tests set its velocity to strike the raft).
duration_s: 1.5
output_interval_s: 0.01
time_step_s: 5.0e-5
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 0.0}
bond:
  create: touching
  gap_m: 0.0
  strength_pa: 1.0e5
particles:
  - {id: 100, radius_m: 0.3, position_m: [-0.3, -0.2, 1.0], kinematic: true}
clumps:
  - id: 1
    position_m: [-0.3, 0, -0.17]
    velocity_mps: [0, 0, 0.2]
    members:
      - {id: 1, offset_m: [0, -0.2, 0], radius_m: 0.3}
      - {id: 2, offset_m: [0, 0.2, 0], radius_m: 0.3}
  - id: 2
    position_m: [0.3, 0, -0.17]
    members:
      - {id: 3, offset_m: [0, -0.2, 0], radius_m: 0.3}
      - {id: 4, offset_m: [0, 0.2, 0], radius_m: 0.3}
