# A tiny punch test for the node's rostest: a 2 m domain, 0.8 m indenter, 0.8 m keel.
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 0.0}
geometry:
  domain_radius_m: 2.0
  keel: {thickness_m: 0.8, radius_min_m: 0.2275, radius_max_m: 0.4725}
  consolidated_layer: {thickness_m: 0.85}
  indenter: {diameter_m: 0.8}
packing: {porosity_guess: 0.45, drag_coefficient: 1.0, friction: 0.0, max_time_s: 20.0, file: ""}
bond:
  create: touching
  gap_m: 0.005
  normal_stiffness_npm3: 1.0e8
  shear_factor: 1.0
  strength_pa: 1.3e5
  geometry_strength_factor: 2.0
  disk_scale: 0.5
  dissipation_distance_m: 2.0e-5
run:
  time_step_fraction: 0.2
  indenter_velocity_mps: 0.03
  final_displacement_m: 0.05
  seed: 1
  output_interval_s: 0.02
  threads: 1
