# The paper's Figure 4 study: the maximum indenter force against the bond stiffness, strength and
# disk scale, one at a time around config/punch_paper.yaml's values (the centre point is run once),
# over three keels (seeds): 7 points x 3 seeds = 21 punch runs to 0.3 m, each seed packed once.
# Run it with scripts/paper_figures (sweep, Figure 2 run and the figures), or alone:
#   scripts/ridge_dem sweep config/studies/figure4.yaml --out runs/figure4 --jobs 2
base: ../punch_paper.yaml
design: one_at_a_time
set:
  bond.normal_stiffness_npm3: [1.0e7, 1.0e8, 1.0e9]   # S_Bn over two decades (log axis)
  bond.strength_pa: [1.02e5, 2.04e5, 4.08e5]          # sigma_cr: 0.5x, 1x, 2x the calibrated value
  bond.disk_scale: [0.25, 0.5, 1.0]                   # BDS
  run.final_displacement_m: [0.3]                     # every run: past the peak, enough to classify
  run.threads: [1]                                    # every run: two one-thread jobs on two cores
seeds: [1, 2, 3]
