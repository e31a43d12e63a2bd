#!/usr/bin/env python3
"""The time-step study of docs/time_step_study.md: the punch (or, with --structure, the keel against
the structure) on several seeds at several fractions of the Rayleigh step, plus the head-on
restitution (over 16 contact onsets within a step) and the bonded pair's peak at the same steps.

Usage: scripts/time_step_study.py OUT_DIR [--config config/punch_paper.yaml] [--seeds 1,2,3,4,5]
       [--fractions 0.1,0.2,0.3,0.4,0.5,0.6] [--bond-fraction B] [--displacement-m 0.1] [--threads 2]
       [--structure] [--markdown FILE]

--structure runs `ridge_dem structure` (default config config/structure_paper.yaml, its whole travel
unless --displacement-m is given) and compares the peak and the steady mean of the horizontal load.

--bond-fraction sets run.time_step_bond_fraction for every punch run (default: the config's); its
runs are named seedS_fF_bB.

       scripts/time_step_study.py --from-sweep SWEEP_DIR [--markdown FILE]

--from-sweep tabulates a finished `ridge_dem sweep` of the structure scenario over
run.time_step_fraction and seeds instead of running anything (config/studies/structure_time_step.yaml:
the 250 seeds a step that a chaotic run needs, on a cluster through --slurm). A seed
without a finished run at every fraction is left out, and said.

Each seed's keel is packed once (in its run at the first fraction) and reused by the other
fractions through packing.file: the packing does not depend on the run's time step. Runs whose
summary.json exists are not run again, so the study resumes where it stopped. Every run is
`ridge_dem punch` or `ridge_dem scene` called with an argument list (no shell).
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RIDGE_DEM = os.path.join(ROOT, "scripts", "ridge_dem")
RAYLEIGH_SMALLEST_S = 7.342e-4  # T_R of the smallest paper block (docs/model.md section 6)
# (radius_m, closing speed_mps) of the head-on restitution checks: docs/model.md's R = 0.35 m pair at
# 0.3 m/s (test/data/pair_collision.yaml's +-0.15 m/s, the first study's one collision), and the
# smallest paper block at 1 m/s, the fastest closing speed the restitution tests use.
RESTITUTION_CASES = [(0.35, 0.3), (0.2275, 1.0)]


def run(args, out_dir):
    summary = os.path.join(out_dir, "summary.json")
    if not os.path.exists(summary):
        result = subprocess.run([RIDGE_DEM] + args + ["--out", out_dir], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        if result.returncode not in (0, 3):  # 3: unstable, reported in the summary
            sys.exit("error: ridge_dem %s failed (%d): %s" % (" ".join(args), result.returncode,
                                                              result.stderr.strip().splitlines()[-1:]))
    with open(summary) as f:
        return json.load(f)


def punch_row(summary):
    e0, e1 = summary.get("energy_initial", {}), summary.get("energy", {})
    created = e1.get("balance_j", math.nan) - e0.get("balance_j", math.nan)
    work = e1.get("boundary_work_j", math.nan)
    return {
        "peak_kn": summary.get("peak_force_n", math.nan) / 1e3,
        "at_mm": summary.get("displacement_at_peak_m", math.nan) * 1e3,
        "mode": summary.get("failure_mode", summary.get("status")),
        "broken": summary.get("bonds_broken", 0),
        "dt_s": summary.get("time_step_s", math.nan),
        "wall_s": summary.get("wall_s", math.nan),
        "rtf": summary.get("real_time_factor", math.nan),
        "ledger": created / work if work else math.nan,
        "status": summary.get("status"),
    }


def structure_row(summary):
    row = punch_row(summary)
    row["peak_kn"] = summary.get("peak_horizontal_force_n", math.nan) / 1e3
    row["mean_kn"] = summary.get("mean_horizontal_force_n", math.nan) / 1e3
    row["mode"] = summary.get("status")
    return row


def restitution_over_phases(out_dir, dt_s, radius_m, speed_mps, phases=16):
    """Head-on restitution of the pair of test/data/pair_collision.yaml, radius `radius_m`, closing
    at `speed_mps` (each at half of it), run `phases` times with the pair starting (1 mm + k/phases
    of one step's approach) apart, k = 0 .. phases-1, so that the contacts begin at evenly spread
    points within a step: a single collision samples one such point, and at a coarse step its
    restitution depends on it. Returns the restitutions, run by run."""
    cors = []
    for k in range(phases):
        gap = 1e-3 + k / phases * speed_mps * dt_s
        x0, half = radius_m + 0.5 * gap, 0.5 * speed_mps
        sets = ["time_step_s=%r" % dt_s, "duration_s=%r" % (gap / speed_mps + 0.05)]
        for index, sign in ((0, -1.0), (1, 1.0)):
            sets += ["particles.%d.radius_m=%r" % (index, radius_m),
                     "particles.%d.position_m=[%r,0,0]" % (index, sign * x0),
                     "particles.%d.velocity_mps=[%r,0,0]" % (index, -sign * half)]
        run_dir = os.path.join(out_dir, "onset%02d" % k)
        run(["scene", os.path.join(ROOT, "test", "data", "pair_collision.yaml")] +
            [arg for key in sets for arg in ("--set", key)], run_dir)
        with open(os.path.join(run_dir, "particles.csv")) as f:
            rows = list(csv.DictReader(f))
        last_time = max(float(r["time_s"]) for r in rows)
        vx = {int(r["id"]): float(r["vx_mps"]) for r in rows if float(r["time_s"]) == last_time}
        cors.append((vx[1] - vx[0]) / speed_mps)
    return cors


def bonded_pair_peak_n(out_dir, dt_s):
    run(["scene", os.path.join(ROOT, "test", "data", "bonded_pair.yaml"), "--set", "time_step_s=%.6g" % dt_s,
         "--set", "output_interval_s=%.6g" % dt_s], out_dir)
    with open(os.path.join(out_dir, "bonds.csv")) as f:
        return max(abs(float(r["normal_force_n"])) for r in csv.DictReader(f))


def sweep_rows(sweep_dir):
    """The seeds, the fractions and the rows of a finished structure sweep over run.time_step_fraction."""
    try:
        with open(os.path.join(sweep_dir, "sweep.json")) as f:
            plan = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit("error: --from-sweep: %s is not a sweep directory (%s)" % (sweep_dir, e))
    if plan.get("scenario") != "structure":
        sys.exit("error: --from-sweep: %s is a sweep of the %s scenario; this table is the structure's"
                 % (sweep_dir, plan.get("scenario", "punch")))
    if "run.time_step_fraction" not in plan["keys"]:
        sys.exit("error: --from-sweep: %s does not sweep run.time_step_fraction (its keys: %s)"
                 % (sweep_dir, ", ".join(plan["keys"])))
    column = plan["keys"].index("run.time_step_fraction")
    found = {}
    for entry in plan["runs"]:
        summary = os.path.join(sweep_dir, "runs", "%04d" % entry["index"], "summary.json")
        if os.path.exists(summary):
            with open(summary) as f:
                found[(entry["seed"], float(entry["values"][column]))] = structure_row(json.load(f))
    fractions = sorted({float(entry["values"][column]) for entry in plan["runs"]})
    all_seeds = sorted({entry["seed"] for entry in plan["runs"]})
    seeds = [s for s in all_seeds if all((s, x) in found for x in fractions)]
    if len(seeds) < len(all_seeds):
        print("%d of %d seeds left out: not finished at every fraction" % (len(all_seeds) - len(seeds), len(all_seeds)))
    if not seeds:
        sys.exit("error: --from-sweep: no seed of %s has finished at every fraction" % sweep_dir)
    return seeds, fractions, found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", nargs="?")
    parser.add_argument("--from-sweep", metavar="SWEEP_DIR", help="tabulate a finished structure sweep instead")
    parser.add_argument("--config", help="default config/punch_paper.yaml, or structure_paper.yaml with --structure")
    parser.add_argument("--seeds", default="1,2,3,4,5")
    parser.add_argument("--fractions", default="0.1,0.2,0.3,0.4,0.5,0.6")
    parser.add_argument("--bond-fraction", type=float, help="run.time_step_bond_fraction (default: the config's)")
    parser.add_argument("--displacement-m", type=float, help="the punch's final displacement (default 0.1 m) or the "
                        "structure's travel (default: the config's)")
    parser.add_argument("--structure", action="store_true", help="the keel against the structure")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--markdown", help="write the tables to this file")
    a = parser.parse_args()
    if a.from_sweep:
        if a.out_dir:
            sys.exit("error: --from-sweep runs nothing: give no OUT_DIR")
        structure_tables(a, *sweep_rows(a.from_sweep))
        return
    if not a.out_dir:
        sys.exit("error: give OUT_DIR (or --from-sweep SWEEP_DIR)")
    a.config = a.config or os.path.join(ROOT, "config", "structure_paper.yaml" if a.structure else "punch_paper.yaml")
    if a.displacement_m is None and not a.structure:
        a.displacement_m = 0.1
    seeds = [int(s) for s in a.seeds.split(",")]
    fractions = [float(x) for x in a.fractions.split(",")]
    if not (1 <= len(seeds) <= 100 and 1 <= len(fractions) <= 20):
        sys.exit("error: --seeds takes 1 to 100 seeds and --fractions 1 to 20 values")
    if any(not (0.0 < x <= 1.0) for x in fractions):
        sys.exit("error: --fractions must lie in (0, 1], the range of run.time_step_fraction")
    if a.bond_fraction is not None and not (0.0 < a.bond_fraction <= 1.0):
        sys.exit("error: --bond-fraction must lie in (0, 1], the range of run.time_step_bond_fraction")

    rows = {}
    for seed in seeds:
        keel = None
        for fraction in fractions:
            # The bonds' fraction in the name when it is set, so that a study with another one
            # in the same OUT_DIR does not take these runs for its own.
            out = os.path.join(a.out_dir, "seed%d_f%g" % (seed, fraction) +
                               ("_b%g" % a.bond_fraction if a.bond_fraction is not None else ""))
            args = ["structure" if a.structure else "punch", a.config, "--set", "run.seed=%d" % seed,
                    "--set", "run.time_step_fraction=%g" % fraction, "--set", "run.threads=%d" % a.threads]
            if a.displacement_m is not None:
                args += ["--set", ("structure.travel_m=%g" if a.structure else "run.final_displacement_m=%g")
                         % a.displacement_m]
            if a.bond_fraction is not None:
                args += ["--set", "run.time_step_bond_fraction=%g" % a.bond_fraction]
            if keel:
                args += ["--set", "packing.file=" + keel]
            rows[(seed, fraction)] = (structure_row if a.structure else punch_row)(run(args, out))
            keel = keel or os.path.join(out, "keel.csv")
            r = rows[(seed, fraction)]
            print("seed %d  fraction %.2f  dt %.3g s  peak %.1f kN at %.1f mm  %s%s  broken %d  %.1f s" %
                  (seed, fraction, r["dt_s"], r["peak_kn"], r["at_mm"], r["mode"],
                   "  steady mean %.1f kN" % r["mean_kn"] if a.structure else "", r["broken"], r["wall_s"]),
                  flush=True)
    if a.structure:
        structure_tables(a, seeds, fractions, rows)
        return

    lines = ["| fraction | dt (s) | mean peak (kN) | vs 0.1 | seed min-max (kN) | at peak (mm) | modes | broken "
             "(mean) | ledger drift / work | wall (s, mean) | " +
             " | ".join("restitution R %g at %g m/s: mean (min-max)" % c for c in RESTITUTION_CASES) +
             " | bonded-pair peak (N) |",
             "|---|---|---|---|---|---|---|---|---|---|" + "---|" * len(RESTITUTION_CASES) + "---|"]
    reference = None
    for fraction in fractions:
        group = [rows[(s, fraction)] for s in seeds]
        peaks = [r["peak_kn"] for r in group]
        mean = statistics.mean(peaks)
        reference = reference if reference is not None else mean
        dt = group[0]["dt_s"]
        cors = [restitution_over_phases(os.path.join(a.out_dir, "restitution_f%g_r%g_v%g" % (fraction, r, v)),
                                        fraction * RAYLEIGH_SMALLEST_S, r, v) for r, v in RESTITUTION_CASES]
        pair = bonded_pair_peak_n(os.path.join(a.out_dir, "bonded_pair_f%g" % fraction), fraction * RAYLEIGH_SMALLEST_S)
        modes = "/".join(sorted(set(r["mode"] for r in group)))
        lines.append("| %.2g | %.3g | %.1f | %+.1f %% | %.1f-%.1f | %.1f | %s | %.0f | %.2g | %.1f | %s | %.1f |" % (
            fraction, dt, mean, 100.0 * (mean / reference - 1.0), min(peaks), max(peaks),
            statistics.mean(r["at_mm"] for r in group), modes, statistics.mean(r["broken"] for r in group),
            statistics.mean(r["ledger"] for r in group), statistics.mean(r["wall_s"] for r in group),
            " | ".join("%.4f (%.4f-%.4f)" % (statistics.mean(c), min(c), max(c)) for c in cors), pair))
    lines.append("")
    lines.append("| seed | " + " | ".join("%g" % f for f in fractions) + " |")
    lines.append("|---|" + "---|" * len(fractions))
    for seed in seeds:
        lines.append("| %d | " % seed + " | ".join("%.1f %s" % (rows[(seed, f)]["peak_kn"], rows[(seed, f)]["mode"][:4])
                                                for f in fractions) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)


def paired_change(rows, seeds, fraction, reference, field):
    """The change of the seeds' mean of `field` from the reference fraction to `fraction`, and twice
    its standard error (from the seeds' paired differences), both relative to the reference mean."""
    ref = statistics.mean(rows[(s, reference)][field] for s in seeds)
    diffs = [rows[(s, fraction)][field] - rows[(s, reference)][field] for s in seeds]
    two_se = 2.0 * statistics.stdev(diffs) / math.sqrt(len(diffs)) if len(diffs) > 1 else math.nan
    return statistics.mean(diffs) / ref, two_se / ref


def structure_tables(a, seeds, fractions, rows):
    """The structure's table: peak and steady mean against the smallest fraction's, with twice the
    standard error of each change (a chaotic run: the seeds' mean is what a step can be judged on),
    and seed by seed for up to ten seeds."""
    lines = ["| fraction | dt (s) | mean peak (kN) | vs %g (+- 2 SE) | largest seed change | mean steady load (kN) | "
             "vs %g (+- 2 SE) | largest seed change | broken (mean) | ledger drift / work | wall (s, mean) | "
             "real-time factor |" % (fractions[0], fractions[0]),
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for fraction in fractions:
        group = [rows[(s, fraction)] for s in seeds]
        peak = statistics.mean(r["peak_kn"] for r in group)
        mean = statistics.mean(r["mean_kn"] for r in group)
        peak_change, peak_se = paired_change(rows, seeds, fraction, fractions[0], "peak_kn")
        mean_change, mean_se = paired_change(rows, seeds, fraction, fractions[0], "mean_kn")
        seed_peak = max(abs(rows[(s, fraction)]["peak_kn"] / rows[(s, fractions[0])]["peak_kn"] - 1.0) for s in seeds)
        seed_mean = max(abs(rows[(s, fraction)]["mean_kn"] / rows[(s, fractions[0])]["mean_kn"] - 1.0) for s in seeds)
        lines.append("| %.2g | %.3g | %.1f | %+.1f %% +- %.1f %% | %.1f %% | %.1f | %+.1f %% +- %.1f %% | %.1f %% | %.0f | "
                     "%.2g | %.1f | %.2f |" % (
                         fraction, group[0]["dt_s"], peak, 100.0 * peak_change, 100.0 * peak_se, 100.0 * seed_peak,
                         mean, 100.0 * mean_change, 100.0 * mean_se, 100.0 * seed_mean,
                         statistics.mean(r["broken"] for r in group), statistics.mean(r["ledger"] for r in group),
                         statistics.mean(r["wall_s"] for r in group), statistics.mean(r["rtf"] for r in group)))
    if len(seeds) <= 10:
        lines.append("")
        lines.append("| seed | " + " | ".join("%g: peak / steady (kN)" % f for f in fractions) + " |")
        lines.append("|---|" + "---|" * len(fractions))
        for seed in seeds:
            lines.append("| %d | " % seed + " | ".join("%.1f / %.1f" % (rows[(seed, f)]["peak_kn"],
                                                                     rows[(seed, f)]["mean_kn"]) for f in fractions) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
