# One ice sphere dropped into still water settles at its floating draft h = 1.5978 R
# (centre at z = -0.5978 R = -0.2092 m for R = 0.35 m); drag damps the heave.
duration_s: 40.0
output_interval_s: 0.05
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 1.0}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, 0.1]}
