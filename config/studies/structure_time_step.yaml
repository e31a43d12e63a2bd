# The structure scenario's time-step study at the size its chaos asks for (docs/time_step_study.md):
# the keel against the structure (config/structure_paper.yaml) at four fractions of the Rayleigh
# step, each over 250 keels, so that each fraction's change of the mean peak and steady load from
# the 0.1 row has twice its standard error below 2 %. 1000 runs of one thread, about two and a half
# minutes each at 0.4 on one core of this project's development machine and four times that at
# 0.1, some 65 core-hours in all: a cluster's job. Each seed's keel is packed once and shared by
# its four runs.
#   scripts/ridge_dem sweep config/studies/structure_time_step.yaml --out runs/dt_structure --slurm
#   sbatch runs/dt_structure/sweep.sbatch        # then, once the array has finished:
#   scripts/ridge_dem sweep --collect runs/dt_structure
#   scripts/time_step_study.py --from-sweep runs/dt_structure --markdown runs/dt_structure/table.md
base: ../structure_paper.yaml
set:
  run.time_step_fraction: [0.1, 0.4, 0.55, 0.7]
  run.time_step_bond_fraction: [0.6]   # every run: the bonds' bound below the Rayleigh fractions
  run.threads: [1]                     # every run: one core a task
seeds: [
        1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
        21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40,
        41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60,
        61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80,
        81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100,
        101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116, 117, 118, 119, 120,
        121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135, 136, 137, 138, 139, 140,
        141, 142, 143, 144, 145, 146, 147, 148, 149, 150, 151, 152, 153, 154, 155, 156, 157, 158, 159, 160,
        161, 162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176, 177, 178, 179, 180,
        181, 182, 183, 184, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197, 198, 199, 200,
        201, 202, 203, 204, 205, 206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216, 217, 218, 219, 220,
        221, 222, 223, 224, 225, 226, 227, 228, 229, 230, 231, 232, 233, 234, 235, 236, 237, 238, 239, 240,
        241, 242, 243, 244, 245, 246, 247, 248, 249, 250]
