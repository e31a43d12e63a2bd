# A sphere dropped onto a rigid plane settles at the Hertz overlap that carries its weight.
duration_s: 2.0
output_interval_s: 0.01
walls:
  - {name: floor, type: plane, point_m: [0, 0, 0], normal: [0, 0, 1], material: {youngs_modulus_pa: .inf}}
particles:
  - {id: 0, radius_m: 0.35, position_m: [0, 0, 0.36]}
