# The punch-through test of Sorsimo & Heinonen (2014), Table 1; full-scale test #0/2000
# (Heinonen 2004) peaked at 792 kN. Freeze-bond values: the repository defaults, the strength calibrated on
# seeds 1-3 (docs/punch_runs.md); every bond key accepts the paper's range.
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 0.0}   # the paper names only buoyancy
geometry:
  domain_radius_m: 10.0
  keel: {thickness_m: 4.6, radius_min_m: 0.2275, radius_max_m: 0.4725}
  consolidated_layer: {thickness_m: 0.85}    # floats at its freeboard, 0.089 m
  indenter: {diameter_m: 3.0}                # the cut plug in the layer's central hole
packing:
  porosity_guess: 0.4        # sets the block count for the 4.6 m thickness; the achieved value is reported
  drag_coefficient: 1.0      # water drag while packing only, to settle quickly
  friction: 0.0              # sliding friction while packing only: 0 packs densely
  max_time_s: 60.0
  file: ""                   # a keel.csv of an earlier run to reuse the same packing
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
