# A free bonded pair of the smallest blocks with the stiffest bonds of the paper's ranges
# (S_Bn = 1e9, beta = 5, BDS = 1): the bonded stability bound is about 1.74e-4 s.
duration_s: 0.2
output_interval_s: 0.01
gravity_mps2: [0, 0, 0]
bond:
  create: touching
  normal_stiffness_npm3: 1.0e9
  shear_factor: 5.0
  strength_pa: 1.0e9
  disk_scale: 1.0
  dissipation_distance_m: 2.0e-5
material: {restitution: 1.0, friction: 0.0, rolling_friction: 0.0}
particles:
  - {id: 0, radius_m: 0.2275, position_m: [-0.2275, 0, 0]}
  - {id: 1, radius_m: 0.2275, position_m: [0.2275, 0, 0], velocity_mps: [0.001, 0.002, 0.0005],
     angular_velocity_radps: [0.01, 0.0, 0.02]}
