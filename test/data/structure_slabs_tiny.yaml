# config/structure_quick.yaml on slab blocks (config/punch_slabs.yaml's), a 1 m keel, for the tests.
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 0.0}   # the paper names only buoyancy
geometry:
  domain: {length_m: 10.0, width_m: 6.0}     # a box centred on the origin; x is the structure's travel
  keel: {thickness_m: 1.0}
  consolidated_layer: {thickness_m: 0.85}    # a rigid slab at its freeboard, 0.089 m
structure:
  diameter_m: 1.2            # a rigid vertical cylinder through the layer and the keel
  velocity_mps: 0.03         # along +x; the keel's far field and the domain stay at rest
  start_x_m: -2.0            # the axis at the start: 2.4 m of keel behind it, 5.8 m ahead at the end
  travel_m: 0.3
  steady_from_m: 0.15        # mean_horizontal_force_n over displacements from here to the end
packing:
  block_shape: slab
  slab: {thickness_min_m: 0.32, thickness_max_m: 0.5, length_ratio_min: 2.0, length_ratio_max: 3.0,
         width_ratio_min: 1.25, width_ratio_max: 2.0, members_along_length: 3, members_along_width: 2}
  porosity_guess: 0.4
  drag_coefficient: 1.0      # water drag while packing only, to settle quickly
  friction: 0.0              # sliding friction while packing only: 0 packs densely
  max_time_s: 30.0
bond:
  create: touching           # touching | none (the cohesionless case)
  gap_m: 0.005
  normal_stiffness_npm3: 1.0e8
  shear_factor: 1.0
  strength_pa: 1.0e5             # as punch_quick.yaml
  geometry_strength_factor: 2.0
  disk_scale: 0.5
  dissipation_distance_m: 2.0e-5
  compression_counts: true
  bond_to_layer: true
  bond_to_wall: true             # the domain's sides stand for the rest of the ridge
  bond_to_structure: false       # a drifting keel meets the structure unfrozen
run:
  time_step_fraction: 0.4
  time_step_bond_fraction: 0.5
  seed: 1
  output_interval_s: 0.05
  threads: 2
  work_chunks: 16
iso19906:
  cohesion_pa: 8342.0           # c: plug_shear_stress_pa of `ridge_dem punch config/punch_quick.yaml` (seed 1: 46.5 kN at the punch step 0.6 / 0.5; 46.4 kN, 8323 Pa, at 0.7 / 0.6)
  # friction_angle_deg: 26.57    # phi; default atan(material.friction): the blocks' friction as the rubble's
