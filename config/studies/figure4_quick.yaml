# The Figure 4 study at the scale of config/punch_quick.yaml (a 4 m domain, a 1.5 m keel of about
# 175 blocks): the same design as figure4.yaml around punch_quick.yaml's bond values, for a first
# look in minutes. `scripts/paper_figures --quick` runs it.
base: ../punch_quick.yaml
design: one_at_a_time
set:
  bond.normal_stiffness_npm3: [1.0e7, 1.0e8, 1.0e9]
  bond.strength_pa: [5.0e4, 1.0e5, 2.0e5]
  bond.disk_scale: [0.25, 0.5, 1.0]
  run.final_displacement_m: [0.3]
  run.threads: [1]
seeds: [1, 2, 3]
