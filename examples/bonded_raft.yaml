# A raft of seven frozen-together ice blocks (R = 0.3 m) floats at its draft; a kinematic block
# strikes the middle one at 0.1 m/s and presses it down. The two bonds of the middle block break
# at the impact and the halves float on. bonds.csv shows each bond's state, damage and loads over time;
# particles.csv row of id 9 gives the force on the pusher.
duration_s: 3.0
output_interval_s: 0.02
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 1.0}
bond:
  create: touching
  normal_stiffness_npm3: 1.0e8
  shear_factor: 1.0
  strength_pa: 7.0e4
  geometry_strength_factor: 2.0
  disk_scale: 0.8
  dissipation_distance_m: 2.0e-5
particles:
  - {id: 0, radius_m: 0.3, position_m: [-1.8, 0, -0.1793]}
  - {id: 1, radius_m: 0.3, position_m: [-1.2, 0, -0.1793]}
  - {id: 2, radius_m: 0.3, position_m: [-0.6, 0, -0.1793]}
  - {id: 3, radius_m: 0.3, position_m: [0.0, 0, -0.1793]}
  - {id: 4, radius_m: 0.3, position_m: [0.6, 0, -0.1793]}
  - {id: 5, radius_m: 0.3, position_m: [1.2, 0, -0.1793]}
  - {id: 6, radius_m: 0.3, position_m: [1.8, 0, -0.1793]}
  - id: 9
    radius_m: 0.25
    position_m: [0, 0, 0.4]
    kinematic: true
    velocity_schedule:
      - {until_s: 2.0, velocity_mps: [0, 0, -0.1]}
