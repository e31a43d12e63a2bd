# Twelve spheres bounce in a closed box under gravity: with e = 1 and no friction the energy is
# conserved; with dissipation the ledger (stored + dissipated) must still balance.
duration_s: 3.0
output_interval_s: 0.05
material: {restitution: 1.0, friction: 0.0, rolling_friction: 0.0}
walls:
  - {name: floor, type: plane, point_m: [0, 0, 0], normal: [0, 0, 1]}
  - {name: roof, type: plane, point_m: [0, 0, 3], normal: [0, 0, -1]}
  - {name: x_lo, type: plane, point_m: [-1.5, 0, 0], normal: [1, 0, 0]}
  - {name: x_hi, type: plane, point_m: [1.5, 0, 0], normal: [-1, 0, 0]}
  - {name: y_lo, type: plane, point_m: [0, -1.5, 0], normal: [0, 1, 0]}
  - {name: y_hi, type: plane, point_m: [0, 1.5, 0], normal: [0, -1, 0]}
particles:
  - {id: 0, radius_m: 0.30, position_m: [-0.8, -0.8, 0.5], velocity_mps: [1.0, 0.5, 0.0], angular_velocity_radps: [0, 1, 0]}
  - {id: 1, radius_m: 0.25, position_m: [0.0, -0.8, 0.6], velocity_mps: [-0.5, 0.8, 0.2]}
  - {id: 2, radius_m: 0.35, position_m: [0.8, -0.8, 0.7], velocity_mps: [0.3, -0.2, 1.0]}
  - {id: 3, radius_m: 0.30, position_m: [-0.8, 0.0, 0.8], velocity_mps: [0.0, 0.0, -1.0]}
  - {id: 4, radius_m: 0.28, position_m: [0.0, 0.0, 0.5], velocity_mps: [1.2, 0.0, 0.0]}
  - {id: 5, radius_m: 0.32, position_m: [0.8, 0.0, 0.9], velocity_mps: [-1.0, 0.3, 0.0]}
  - {id: 6, radius_m: 0.26, position_m: [-0.8, 0.8, 1.1], velocity_mps: [0.4, -0.6, 0.0]}
  - {id: 7, radius_m: 0.34, position_m: [0.0, 0.8, 1.3], velocity_mps: [0.0, -1.0, 0.5]}
  - {id: 8, radius_m: 0.30, position_m: [0.8, 0.8, 1.5], velocity_mps: [-0.7, -0.7, 0.0]}
  - {id: 9, radius_m: 0.27, position_m: [-0.4, -0.4, 2.0], velocity_mps: [0.5, 0.5, -0.5]}
  - {id: 10, radius_m: 0.31, position_m: [0.4, 0.4, 2.2], velocity_mps: [-0.5, 0.2, 0.0]}
  - {id: 11, radius_m: 0.29, position_m: [0.4, -0.4, 2.5], velocity_mps: [0.0, 0.9, -0.3]}
