# One ice sphere released 0.1 m above its floating position; drag damps the heave.
duration_s: 60.0
output_interval_s: 0.01
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 1.0}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, -0.1092]}
