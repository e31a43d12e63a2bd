# A kinematic sphere follows a velocity schedule and pushes a free sphere resting on a floor.
duration_s: 0.6
output_interval_s: 0.01
walls:
  - {name: floor, type: plane, point_m: [0, 0, 0], normal: [0, 0, 1]}
particles:
  - {id: 0, radius_m: 0.3, position_m: [0, 0, 0.29996]}
  - id: 7
    radius_m: 0.3
    position_m: [-0.7, 0, 0.29996]
    kinematic: true
    velocity_schedule:
      - {until_s: 0.3, velocity_mps: [0.5, 0, 0]}
      - {until_s: 0.5, velocity_mps: [0, 0, 0]}
