# structure_paper.yaml with a compliant structure: the same keel, bonds and travel, but the 3 m
# cylinder is a mass on a spring and dashpot to its support, and the support moves at 0.03 m/s
# (docs/drive_modes.md). Its first mode is monopile-like: 200 t of modal mass (structure and
# added water) at 1 Hz, 2 % of critical damping: k = m (2 pi f)^2 = 7.9 MN/m, so that the
# keel's load of the rigid run (about 1 MN) bends it by about 0.1 m, and the ice meets a
# structure that can vibrate in the band where ice-induced vibration of bridge piers, channel
# markers and lighthouses (about 0.5-2.5 Hz) is reported.
# The domain, keel and travel are structure_paper.yaml's (its header says why).
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 0.0}   # the paper names only buoyancy
geometry:
  domain: {length_m: 24.0, width_m: 18.0}    # a box centred on the origin; x is the structure's travel
  keel: {thickness_m: 4.6, radius_min_m: 0.2275, radius_max_m: 0.4725}
  consolidated_layer: {thickness_m: 0.85}    # a rigid slab at its freeboard, 0.089 m
structure:
  diameter_m: 3.0            # a rigid vertical cylinder through the layer and the keel
  velocity_mps: 0.03         # along +x; the keel's far field and the domain stay at rest
  start_x_m: -4.0
  travel_m: 2.5
  steady_from_m: 1.0         # mean_horizontal_force_n over displacements from here to the end
packing:
  porosity_guess: 0.4
  drag_coefficient: 1.0      # water drag while packing only, to settle quickly
  friction: 0.0              # sliding friction while packing only: 0 packs densely
  max_time_s: 60.0
  file: ""                   # a keel.csv of an earlier run of this config to reuse the same packing
bond:
  create: touching           # touching | none (the cohesionless case)
  gap_m: 0.005
  normal_stiffness_npm3: 1.0e8
  shear_factor: 1.0
  strength_pa: 2.04e5            # calibrated on the punch test to 792 kN, seeds 1-3 (docs/punch_runs.md)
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
  output_interval_s: 0.01     # 100 samples a period of the structure's 1 Hz
  threads: 2
  work_chunks: 16
iso19906:
  # c: the calibrated punch's plug shear stress, peak / (pi D h_k), mean of seeds 1-3
  # (850.1, 769.2, 799.4 kN on keels of 4.77, 4.69, 4.69 m: 18.92, 17.41, 18.10 kPa;
  # docs/calibration/punch_paper_792kN.json).
  cohesion_pa: 18100.0
  # friction_angle_deg: 26.57    # phi; default atan(material.friction): the blocks' friction as the rubble's
drive:
  mode: compliant
  support: schedule          # the support moves at structure.velocity_mps to structure.travel_m
  mass_kg: 2.0e5
  stiffness_npm: 7.8957e6    # 2e5 (2 pi 1 Hz)^2
  damping_ratio: 0.02
