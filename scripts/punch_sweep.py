#!/usr/bin/env python3
"""Runs the paper's punch test for a list of freeze-bond variants on one saved keel and writes the
table docs/punch_runs.md (peak force, displacement at peak, failure mode, bonds, timing), with the
command of every run. Usage: scripts/punch_sweep.py KEEL_CSV OUT_DIR [TABLE_MD]
(the table in the repository: scripts/punch_sweep.py docs/punch_keel_seed1.csv runs/sweep)"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "config", "punch_paper.yaml")
BINARY = os.path.join(ROOT, ".catkin_ws", "devel", "lib", "ice_ridge_dem", "ridge_dem")

# The table of docs/punch_runs.md: on docs/punch_keel_seed1.csv, around sigma_cr = 1.3e5 Pa.
BASE = ["run.final_displacement_m=0.3", "bond.strength_pa=1.3e5"]
# (name, overrides): the calibration, then one parameter at a time around it (paper Figure 4).
RUNS = [
    ("defaults", []),
    ("cohesionless", ["bond.create=none"]),
    ("stiffness 1e7", ["bond.normal_stiffness_npm3=1e7"]),
    ("stiffness 1e9", ["bond.normal_stiffness_npm3=1e9"]),
    ("strength 0.5x", ["bond.strength_pa=%g" % (0.5 * 1.3e5)]),
    ("strength 2x", ["bond.strength_pa=%g" % (2.0 * 1.3e5)]),
    ("disk scale 0.25", ["bond.disk_scale=0.25"]),
    ("disk scale 1.0", ["bond.disk_scale=1.0"]),
]


def main(keel, out_dir, table):
    rows = []
    for name, overrides in RUNS:
        run_dir = os.path.join(out_dir, name.replace(" ", "_"))
        args = [BINARY, "punch", CONFIG, "--out", run_dir, "--set", "packing.file=" + keel] + sum(
            (["--set", o] for o in BASE + overrides), [])
        print("running", name, flush=True)
        subprocess.run(args, check=False, stderr=subprocess.DEVNULL)
        try:
            s = json.load(open(os.path.join(run_dir, "summary.json")))
        except OSError:
            continue
        b = s["config"]["bond"]
        rows.append("| %s | %s | %.3g | %.3g | %.2f | %.1f | %.3f | %s | %d | %d | %.0f | %.2f | `%s` |" % (
            name, b["create"], b["normal_stiffness_npm3"], b["strength_pa"], b["disk_scale"],
            s["peak_force_n"] / 1e3, s["displacement_at_peak_m"], s["failure_mode"], s["bond_count_initial"],
            s["bonds_broken"], s["wall_s"], s["real_time_factor"],
            "scripts/ridge_dem punch config/punch_paper.yaml --out DIR --set packing.file=KEEL " +
            " ".join("--set " + o for o in BASE + overrides)))
        with open(table, "w") as f:
            f.write("# Punch runs of config/punch_paper.yaml\n\n")
            f.write("All runs reuse one keel (seed 1, %d blocks), written by the first run of\n" % s["particle_count"])
            f.write("`scripts/ridge_dem punch config/punch_paper.yaml --out runs/paper`, and run to 0.3 m of\n")
            f.write("indenter displacement (`--set run.final_displacement_m=0.3`). Made by `scripts/punch_sweep.py`.\n")
            f.write("Full-scale test #0/2000 (Heinonen 2004): 792 kN.\n\n")
            f.write("| run | bonds | S_Bn (N/m^3) | sigma_cr (Pa) | BDS | peak (kN) | at (m) | mode | bonds formed | broken | wall (s) | RTF | command |\n")
            f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
            f.write("\n".join(rows) + "\n")
    print("wrote", table)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else os.path.join(ROOT, "docs", "punch_runs.md"))
