// ridge_dem punch: the paper's punch-through test on a packed keel.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/scene_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "packing_io.h"
#include "plot_script.h"
#include "plug_shear.h"
#include "progress.h"
#include "run_summary.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "run_job.h"

namespace ice_ridge_dem
{
namespace
{
void writeForceCsv(const std::string& path, const std::vector<DrivenSample>& history, const DriveSettings& drive)
{
  OutputFile out(path);
  std::fprintf(out.get(), "time_s,displacement_m,force_n,bonds_intact,bonds_softening,bonds_broken%s\n",
               driveColumnsHeader(drive).c_str());
  for (const DrivenSample& s : history)
    std::fprintf(out.get(), "%.9g,%.9g,%.9g,%zu,%zu,%zu%s\n", s.time_s, s.displacement_m, s.force_n, s.bonds.intact,
                 s.bonds.softening, s.bonds.broken, driveColumns(drive, s).c_str());
  out.close();
}

/// Plots force.png from force.csv with matplotlib: force against displacement, the peak marked,
/// broken bonds on the second axis. The script is fixed text; the paths and labels reach it only
/// as arguments (argv), never inside a script or a shell command line.
constexpr const char* kPlotScript = R"PY(
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
force_csv, png, title, peak_kn, at_m = sys.argv[1:6]
d, f, broken = [], [], []
with open(force_csv) as rows:
    for row in csv.DictReader(rows):
        d.append(float(row["displacement_m"]))
        f.append(float(row["force_n"]) / 1e3)
        broken.append(float(row["bonds_broken"]))
fig, ax = plt.subplots(figsize=(10, 6))
ax.plot(d, f, lw=2, color="#1f77b4", label="force")
ax.plot([float(at_m)], [float(peak_kn)], "o", color="black", ms=8, label="peak %.1f kN" % float(peak_kn))
ax.set_xlabel("indenter displacement (m)")
ax.set_ylabel("indenter force (kN)")
ax.grid(True)
ax.set_title(title)
ax2 = ax.twinx()
ax2.plot(d, broken, lw=1, color="#d62728", label="bonds broken")
ax2.set_ylabel("bonds broken")
lines = ax.get_lines() + ax2.get_lines()
ax.legend(lines, [line.get_label() for line in lines], loc="upper right")
fig.savefig(png, format="png", dpi=100)
)PY";

/// Plots force.png with kPlotScript. Returns "" on success, otherwise why not (runPlotScript).
std::string plotForce(const std::string& force_csv, const std::string& png, double peak_n, double at_m,
                      const std::string& mode, std::size_t bonds)
{
  char title[160], peak_kn[32], at[32];
  std::snprintf(title, sizeof title, "peak %.1f kN at %.3f m, %s breakage (%zu bonds formed)", peak_n / 1e3, at_m,
                mode.c_str(), bonds);
  std::snprintf(peak_kn, sizeof peak_kn, "%.6g", peak_n / 1e3);
  std::snprintf(at, sizeof at, "%.6g", at_m);
  return runPlotScript(kPlotScript, { force_csv, png, title, peak_kn, at }, { png });
}
}  // namespace

int runPunchCommand(const CommandLine& cmd)
{
  RunJob job;
  job.input = cmd.input;
  job.out_dir = cmd.out_dir;
  job.snapshots = cmd.snapshots;
  job.vtk = cmd.vtk;
  job.checkpoint_interval_s = cmd.checkpoint_interval_s;
  KeelFile loaded;
  try
  {
    PunchConfig config = loadPunchFile(cmd.input, cmd.overrides);
    loaded = readConfiguredKeel(config, cmd.input);
    job.config = RunConfig(std::move(config));
    checkReplayable(job.config, cmd.input);
    checkKeelFitsMemory(job.config, loaded, cmd.input);
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem punch: %s\n", e.what());
    return kExitBadInput;
  }
  OutputSet outputs(cmd.out_dir, runOutputNames(Scenario::Punch), "ridge_dem punch " + cmd.input);
  prepareKeel(job, loaded, "ridge_dem punch");
  DrivenRun run = job.config.makeRun(job.keel);
  PunchSnapshots snapshots;
  return finishRun(job, run, snapshots, outputs, "ridge_dem punch");
}

std::string writePunchOutputs(const RunJob& job, const DrivenRun& run, OutputSet& outputs, nlohmann::json& summary,
                              const char* command)
{
  const PunchSpec& spec = job.config.keel();
  const FailureMode mode = classifyFailure(run.history(), run.bondsFormed());
  const std::string force_csv = outputs.stagedPath("force.csv");
  writeForceCsv(force_csv, run.history(), spec.drive);
  summary["peak_force_n"] = run.peakForceN();
  summary["displacement_at_peak_m"] = run.displacementAtPeakM();
  summary["failure_mode"] = failureModeName(mode);
  summary["plug_shear_stress_pa"] =
      plugShearStressPa(run.peakForceN(), spec.geometry.indenter_diameter_m, job.keel.thickness_m);
  writeTextFile(outputs.stagedPath("summary.json"), summary.dump(2) + "\n");
  const std::string plot_problem = plotForce(force_csv, outputs.stagedPath("force.png"), run.peakForceN(),
                                             run.displacementAtPeakM(), failureModeName(mode), run.bondsFormed());
  if (!plot_problem.empty())
    std::fprintf(stderr, "%s: warning: force.png not written: %s\n", command, plot_problem.c_str());
  char detail[160];
  std::snprintf(detail, sizeof detail, "peak %.1f kN at %.3f m, %s breakage", run.peakForceN() / 1e3,
                run.displacementAtPeakM(), failureModeName(mode));
  return detail;
}
}  // namespace ice_ridge_dem
