# The paper's punch-through test (config/punch_paper.yaml) with slab-shaped blocks: rigid clumps of
# 3 x 2 spheres, 0.32-0.5 m thick, two to three times as long and 1.25 to 2 times as wide as thick
# (docs/clumps.md). Their volumes, 0.055-0.39 m^3 (mean 0.204), lie in the paper's sphere blocks'
# range (0.049-0.44 m^3, mean 0.202). Every other value is the paper punch's, the bond strength included.
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 0.0}   # the paper names only buoyancy
geometry:
  domain_radius_m: 10.0
  keel: {thickness_m: 4.6}                   # the blocks are packing.slab's
  consolidated_layer: {thickness_m: 0.85}    # floats at its freeboard, 0.089 m
  indenter: {diameter_m: 3.0}                # the cut plug in the layer's central hole
packing:
  block_shape: slab          # sphere | slab
  slab: {thickness_min_m: 0.32, thickness_max_m: 0.5,
         length_ratio_min: 2.0, length_ratio_max: 3.0,   # length over thickness, at most members_along_length
         width_ratio_min: 1.25, width_ratio_max: 2.0,    # width over thickness, at most the length's
         members_along_length: 3, members_along_width: 2}
  porosity_guess: 0.4        # sets the block count for the 4.6 m thickness; the achieved value is reported
  drag_coefficient: 1.0      # water drag while packing only, to settle quickly
  friction: 0.0              # sliding friction while packing only: 0 packs densely
  max_time_s: 60.0
bond:
  create: touching           # touching | none (the cohesionless case)
  gap_m: 0.005               # pairs closer than this freeze together
  normal_stiffness_npm3: 1.0e8   # S_Bn, paper range [1e3, 1e9]
  shear_factor: 1.0              # beta, [0, 5]
  strength_pa: 2.04e5            # sigma_cr,pp, [1e3, 1e9]; calibrated to 792 kN, seeds 1-3 (docs/punch_runs.md)
  geometry_strength_factor: 2.0  # sigma_cr,pg = 2 sigma_cr,pp
  disk_scale: 0.5                # BDS, [0.1, 1]
  dissipation_distance_m: 2.0e-5 # 20 um
  compression_counts: true
  bond_to_layer: true
  bond_to_indenter: true
  bond_to_wall: true
run:
  time_step_fraction: 0.7        # of the Rayleigh step of the smallest block; 0.7 from the study in docs/time_step_study.md
  time_step_bond_fraction: 0.6   # of the bonded stability bound (the same study)
  indenter_velocity_mps: 0.03
  final_displacement_m: 1.0
  seed: 1
  output_interval_s: 0.05        # force.csv sampling; the peak is taken from every step
  threads: 2                     # [1, 64]; results do not depend on it
  work_chunks: 16                # the step's slabs of the keel, [1, 256]: part of the run (the order of sums)
