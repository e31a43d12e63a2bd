# The Slurm test's sweep: two strengths of the tiny punch, one seed (both tasks share its keel).
base: punch_tiny.yaml
set:
  bond.strength_pa: [5.0e4, 2.0e5]
  run.final_displacement_m: [0.05]
seeds: [1]
