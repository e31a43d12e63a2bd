# A tiny sweep for the tests: two strengths x two seeds of the tiny punch (each run a fraction of a second).
base: punch_tiny.yaml
set:
  bond.strength_pa: [5.0e4, 2.0e5]
  run.final_displacement_m: [0.05]
seeds: [1, 2]
