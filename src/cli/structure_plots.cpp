#include "structure_plots.h"

#include <cstdio>
#include <vector>

#include "plot_script.h"

namespace ice_ridge_dem
{
namespace
{
std::string number(double value)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

constexpr const char* kForceScript = R"PY(
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
force_csv, png = sys.argv[1:3]
peak, at, mean, steady_from, iso = [float(v) for v in sys.argv[3:8]]
d, fh, fv, broken = [], [], [], []
with open(force_csv) as rows:
    for row in csv.DictReader(rows):
        d.append(float(row["displacement_m"]))
        fh.append(float(row["horizontal_force_n"]) / 1e3)
        fv.append(float(row["vertical_force_n"]) / 1e3)
        broken.append(float(row["bonds_broken"]))
fig, ax = plt.subplots(figsize=(10, 6))
ax.plot(d, fh, lw=1.6, color="#1f77b4", label="horizontal force (against the travel)")
ax.plot(d, fv, lw=0.8, color="#9467bd", alpha=0.7, label="vertical force (up)")
ax.plot([at], [peak / 1e3], "o", color="black", ms=8, label="peak %.1f kN" % (peak / 1e3))
if d and d[-1] > steady_from:
    ax.plot([steady_from, d[-1]], [mean / 1e3] * 2, color="#ff7f0e", lw=2.2,
            label="steady mean %.1f kN (from %.2f m)" % (mean / 1e3, steady_from))
ax.axhline(iso / 1e3, color="#2ca02c", ls="--", lw=1.6, label="ISO 19906 keel load %.1f kN" % (iso / 1e3))
ax.set_xlabel("structure displacement (m)")
ax.set_ylabel("force on the structure (kN)")
ax.grid(True)
ax.set_title("keel against a vertical structure: peak %.1f kN, steady mean %.1f kN, ISO 19906 %.1f kN"
             % (peak / 1e3, mean / 1e3, iso / 1e3))
ax2 = ax.twinx()
ax2.plot(d, broken, lw=1, color="#d62728", label="bonds broken")
ax2.set_ylabel("bonds broken")
lines = ax.get_lines() + ax2.get_lines()
ax.legend(lines, [line.get_label() for line in lines], loc="upper right", fontsize=8)
fig.savefig(png, format="png", dpi=100)
)PY";

constexpr const char* kBondScript = R"PY(
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection
bonds_csv, particles_csv, properties_csv, plan_png, side_png = sys.argv[1:6]
diameter, start_x, velocity, underside, bottom, top, peak, at = [float(v) for v in sys.argv[6:14]]
colours = {"intact": "#2ca02c", "softening": "#e6c700", "broken": "#d62728"}
with open(properties_csv) as rows:
    radius = {int(r["id"]): float(r["radius_m"]) for r in csv.DictReader(rows)}
with open(particles_csv) as rows:
    where = {int(r["id"]): (float(r["x_m"]), float(r["y_m"]), float(r["z_m"])) for r in csv.DictReader(rows)}
bonds, t = [], 0.0
with open(bonds_csv) as rows:
    for r in csv.DictReader(rows):
        t = float(r["time_s"])
        a, b = int(r["id_a"]), int(r["id_b"])
        if a in where and b in where:  # pair bonds (a geometry bond has id_b -1)
            bonds.append((where[a], where[b], r["state"]))
x_structure = start_x + velocity * t
half = 0.5 * diameter
counts = {s: sum(1 for _, _, state in bonds if state == s) for s in colours}
label = "at the peak (%.1f kN at d = %.3f m; sample at t = %.1f s)" % (peak / 1e3, at, t)

def draw(ax, project, keep):
    for pid, p in where.items():
        if keep(p):
            u, v = project(p)
            ax.add_patch(plt.Circle((u, v), radius.get(pid, 0.3), color="#c8d7e6", alpha=0.45, lw=0))
    shown = {}
    for state in ("intact", "softening", "broken"):  # broken last: on top
        segments = [(project(p), project(q)) for p, q, s in bonds if s == state and keep(p) and keep(q)]
        shown[state] = len(segments)
        ax.add_collection(LineCollection(segments, colors=colours[state], linewidths=1.6 if state == "broken" else 0.6,
                                         alpha=1.0 if state != "intact" else 0.6))
    ax.set_aspect("equal")
    ax.autoscale_view()
    return shown

fig, ax = plt.subplots(figsize=(12, 8))
draw(ax, lambda p: (p[0], p[1]), lambda p: True)
ax.add_patch(plt.Circle((x_structure, 0.0), half, color="#555555", alpha=0.8))
ax.annotate("", xy=(x_structure + half + 1.5, 0.0), xytext=(x_structure + half + 0.2, 0.0),
            arrowprops=dict(arrowstyle="->", color="k"))
ax.set_xlabel("x (m), the structure's travel")
ax.set_ylabel("y (m)")
ax.set_title("Plan view of every bond %s: %d intact, %d softening, %d broken\n(green intact, yellow softening, "
             "red broken; grey: the structure)" % (label, counts["intact"], counts["softening"], counts["broken"]),
             fontsize=10)
fig.tight_layout()
fig.savefig(plan_png, format="png", dpi=100)

fig, ax = plt.subplots(figsize=(13, 5.5))
shown = draw(ax, lambda p: (p[0], p[2]), lambda p: abs(p[1]) < half)
ax.add_patch(plt.Rectangle((x_structure - half, bottom), diameter, top - bottom, color="#555555", alpha=0.8))
ax.axhline(underside, color="#1f3f7f", lw=1.2)
low = min([p[2] for p in where.values()] + [underside - 1.0]) - 0.5
ax.set_ylim(low, top + 0.3)
ax.set_xlabel("x (m), the structure's travel")
ax.set_ylabel("z (m)")
ax.set_title("Side view of the bonds within |y| < %.2f m of the structure's path %s: %d intact, %d softening, "
             "%d broken\n(blue line: the layer's underside; grey: the structure)"
             % (half, label, shown["intact"], shown["softening"], shown["broken"]), fontsize=10)
fig.tight_layout()
fig.savefig(side_png, format="png", dpi=100)
)PY";
}  // namespace

std::string plotStructureForce(const std::string& force_csv, const std::string& png, const StructurePlotInfo& info)
{
  return runPlotScript(kForceScript, { force_csv, png, number(info.peak_n), number(info.displacement_at_peak_m),
                                       number(info.mean_n), number(info.steady_from_m), number(info.iso_n) },
                       { png });
}

std::string plotStructureBonds(const std::string& bonds_csv, const std::string& particles_csv,
                               const std::string& properties_csv, const std::string& plan_png,
                               const std::string& side_png, const StructurePlotInfo& info)
{
  return runPlotScript(kBondScript,
                       { bonds_csv, particles_csv, properties_csv, plan_png, side_png, number(info.diameter_m),
                         number(info.start_x_m), number(info.velocity_mps), number(info.layer_underside_z_m),
                         number(info.structure_bottom_z_m), number(info.layer_top_z_m), number(info.peak_n),
                         number(info.displacement_at_peak_m) },
                       { plan_png, side_png });
}
}  // namespace ice_ridge_dem
