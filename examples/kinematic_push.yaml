# A kinematic block (the "indenter" of a scene) pushes a floating block down into the water and
# then withdraws; particles.csv gives the force on it (its fz_n), walls.csv the wall reaction.
duration_s: 3.0
output_interval_s: 0.01
water: {level_m: 0.0, density_kgpm3: 1028, drag_coefficient: 1.0}
walls:
  - {name: domain, type: cylinder, axis_point_m: [0, 0, 0], axis: [0, 0, 1], radius_m: 2.0, inside: true}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, -0.2092]}
  - id: 1
    radius_m: 0.3
    position_m: [0, 0, 0.5]
    kinematic: true
    velocity_schedule:
      - {until_s: 1.5, velocity_mps: [0, 0, -0.2]}
      - {until_s: 3.0, velocity_mps: [0, 0, 0.2]}
