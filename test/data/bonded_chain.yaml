# Three ice spheres hang in a vertical chain from a bonded ceiling under gravity (no water).
# The top particle-particle bond carries two weights (2 m g / A_B = 33.7 kPa), the ceiling bond
# three (50.5 kPa against its doubled strength): it holds at strength 1e5 Pa and breaks at 2e4 Pa.
duration_s: 1.0
output_interval_s: 0.01
bond:
  create: touching
  normal_stiffness_npm3: 1.0e8
  shear_factor: 1.0
  strength_pa: 1.0e5
  disk_scale: 0.5
  dissipation_distance_m: 2.0e-5
walls:
  - {name: ceiling, type: plane, point_m: [0, 0, 0], normal: [0, 0, -1], bonded: true}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, -0.35]}
  - {id: 1, radius_m: 0.35, position_m: [0, 0, -1.05]}
  - {id: 2, radius_m: 0.35, position_m: [0, 0, -1.75]}
