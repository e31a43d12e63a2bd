#!/usr/bin/env python3
"""Plots a `ridge_dem scene` output directory: a side view (x-z) of the blocks at the first and
last output time, and the energy ledger over time. Usage: plot_scene.py OUT_DIR [PNG]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def read_rows(path):
    with open(path) as f:
        return [{k: float(v) if k != "name" else v for k, v in row.items()} for row in csv.DictReader(f)]


def side_view(ax, rows, title):
    circles = [Circle((r["x_m"], r["z_m"]), 1.0) for r in rows]
    radii = [r["radius_m"] for r in rows]
    for c, radius in zip(circles, radii):
        c.set_radius(radius)
    coll = PatchCollection(circles, cmap="Blues", edgecolor="k", linewidth=0.2, alpha=0.85)
    coll.set_array(radii)
    ax.add_collection(coll)
    ax.axhline(0.0, color="tab:blue", linewidth=0.8, linestyle="--", label="water level")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(title)
    return coll


def main(out_dir, png):
    particles = read_rows(out_dir + "/particles.csv")
    times = sorted({r["time_s"] for r in particles})
    radius = {int(r["id"]): r["radius_m"] for r in read_rows(out_dir + "/particle_properties.csv")}
    for r in particles:
        r["radius_m"] = radius[int(r["id"])]
    first = [r for r in particles if r["time_s"] == times[0]]
    last = [r for r in particles if r["time_s"] == times[-1]]
    energy = read_rows(out_dir + "/energy.csv")

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [1, 1, 1.1]})
    side_view(axes[0], first, "t = %.2f s" % times[0])
    coll = side_view(axes[1], last, "t = %.2f s" % times[-1])
    axes[1].set_xlim(axes[0].get_xlim())
    axes[1].set_ylim(axes[0].get_ylim())
    fig.colorbar(coll, ax=axes[1], label="block radius (m)", shrink=0.8)
    t = [e["time_s"] for e in energy]
    for key, label in [("kinetic_j", "kinetic"), ("elastic_j", "elastic"),
                       ("damping_dissipated_j", "damping"), ("friction_dissipated_j", "friction"),
                       ("drag_dissipated_j", "drag")]:
        axes[2].plot(t, [e[key] / 1000.0 for e in energy], label=label)
    base = energy[0]["potential_j"]
    axes[2].plot(t, [(base - e["potential_j"]) / 1000.0 for e in energy], "k--", label="potential released")
    axes[2].set_xlabel("time (s)")
    axes[2].set_ylabel("energy (kJ)")
    axes[2].legend(fontsize=8)
    axes[2].set_title("energy ledger")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print("wrote " + png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else sys.argv[1] + "/scene.png")
