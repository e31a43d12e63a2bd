# A horizontal plane rises at 0.2 m/s and lifts a sphere resting on it; walls.csv reports the
# force the sphere exerts on the plane (its weight, once the transient has passed).
duration_s: 1.0
output_interval_s: 0.01
walls:
  - {name: lift, type: plane, point_m: [0, 0, 0], normal: [0, 0, 1], velocity_mps: [0, 0, 0.2]}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, 0.34997]}
