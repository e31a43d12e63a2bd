# Two runs of the tiny punch, the second slow (a 200 times smaller step), for the resume test.
base: punch_tiny.yaml
set:
  run.time_step_fraction: [0.2, 0.001]
  run.final_displacement_m: [0.05]
seeds: [1]
