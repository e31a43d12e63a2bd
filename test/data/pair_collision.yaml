# Two spheres approach head on along x; tests override speeds, radii, restitution and time step.
duration_s: 0.1
output_interval_s: 0.1
gravity_mps2: [0, 0, 0]
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
particles:
  - {id: 0, radius_m: 0.35, position_m: [-0.3505, 0, 0], velocity_mps: [0.15, 0, 0]}
  - {id: 1, radius_m: 0.35, position_m: [0.3505, 0, 0], velocity_mps: [-0.15, 0, 0]}
