# A clump of one sphere (R = 0.35 m) bonded to a bonded wall (x = 0) and to a kinematic sphere
# pulled away along x at 10 mm/s: two bonds in series in pure tension. Both have the section of
# R = 0.35 (r_B = 0.175 m, A_B = 0.096211 m^2) and the stiffness S_Bn A_B, so quasi-statically the
# clump moves at half the pull's speed; it starts at it (5 mm/s), which is then exact in the
# elastic range (no transient). The pair bond (sigma_cr) peaks at 9621.1 N at 1.000 mm of its
# opening, t = 0.2 s, and breaks at 1.020 mm; the wall bond (twice as strong) stays intact, and
# then pulls the freed clump back.
duration_s: 0.25
output_interval_s: 2.0e-4
time_step_s: 2.0e-5
gravity_mps2: [0, 0, 0]
walls:
  - {type: plane, name: wall, point_m: [0, 0, 0], normal: [1, 0, 0], bonded: true}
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
  - {id: 1, radius_m: 0.35, position_m: [1.05, 0, 0], velocity_mps: [0.01, 0, 0], kinematic: true}
clumps:
  - id: 5
    position_m: [0.35, 0, 0]
    velocity_mps: [0.005, 0, 0]
    members:
      - {id: 0, offset_m: [0, 0, 0], radius_m: 0.35}
