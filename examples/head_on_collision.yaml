# Two ice spheres (R = 0.35 m) collide head on at 0.6 m/s relative speed, no gravity or water.
# The separation speed over the approach speed is the restitution, 0.8 (docs/model.md section 5).
duration_s: 0.05
output_interval_s: 0.001
gravity_mps2: [0, 0, 0]
material: {density_kgpm3: 920, youngs_modulus_pa: 2.7e9, poisson_ratio: 0.35,
           restitution: 0.8, friction: 0.5, rolling_friction: 0.001}
particles:
  - {id: 0, radius_m: 0.35, position_m: [-0.352, 0, 0], velocity_mps: [0.3, 0, 0]}
  - {id: 1, radius_m: 0.35, position_m: [0.352, 0, 0], velocity_mps: [-0.3, 0, 0]}
