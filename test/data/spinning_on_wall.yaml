# A sphere resting on a plane spins about the vertical: only rolling friction acts on the spin
# (the contact point does not slide), so omega falls linearly to zero and stays there.
duration_s: 1.0
output_interval_s: 0.01
walls:
  - {name: floor, type: plane, point_m: [0, 0, 0], normal: [0, 0, 1]}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, 0.3498787], angular_velocity_radps: [0, 0, 0.05]}
