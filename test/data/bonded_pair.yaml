# Two kinematic spheres (R = 0.35 m) bonded face to face along x; sphere 1 is pulled away at
# 10 mm/s (pure tension). Tests override the motion for shear, bending, twist and cycles.
# Reference: r_B = 0.175 m, A_B = 0.096211 m^2, peak 9621.1 N at 1.000 mm, zero at 1.020 mm.
duration_s: 0.12
output_interval_s: 2.0e-4
time_step_s: 2.0e-5
gravity_mps2: [0, 0, 0]
bond:
  create: touching
  gap_m: 0.0
  normal_stiffness_npm3: 1.0e8
  shear_factor: 1.0
  strength_pa: 1.0e5
  geometry_strength_factor: 2.0
  disk_scale: 0.5
  dissipation_distance_m: 2.0e-5
particles:
  - {id: 0, radius_m: 0.35, position_m: [-0.35, 0, 0], kinematic: true}
  - {id: 1, radius_m: 0.35, position_m: [0.35, 0, 0], velocity_mps: [0.01, 0, 0], kinematic: true}
