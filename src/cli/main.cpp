// ridge_dem: headless CLI of ice_ridge_dem (scenes, punch and structure runs, studies, benchmarks).
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cli_options.h"
#include "commands.h"
#include "dir_lock.h"
#include "ice_ridge_dem/config/yaml_reader.h"

namespace
{
const char* const kUsage =
    "usage: ridge_dem scene SCENE.yaml --out DIR [--set key=value]... [--vtk]\n"
    "       ridge_dem punch CONFIG.yaml --out DIR [--set key=value]... [--snapshots] [--vtk] [--checkpoint-interval-s T]\n"
    "       ridge_dem resume DIR [--checkpoint-interval-s T]\n"
    "       ridge_dem structure CONFIG.yaml --out DIR [--set key=value]... [--vtk] [--checkpoint-interval-s T]\n"
    "       ridge_dem sweep SWEEP.yaml --out DIR [--jobs N] [--slurm]\n"
    "       ridge_dem sweep --collect DIR\n"
    "       ridge_dem calibrate CONFIG.yaml --target-peak-n F --out DIR [--parameter KEY] [--seeds 1,2,3]\n"
    "                 [--tolerance 0.03] [--jobs N] [--set key=value]...\n"
    "       ridge_dem bench [--particles N] [--steps N] [--threads LIST] [--packing FILE] [--scaling]\n"
    "                 [--punch CONFIG [--punch-displacement-m D]] [--json FILE]\n";

/// The command line of scene and punch; a wrong one is a ConfigError naming the argument, with
/// the subcommand's usage line (one line, like every other bad input).
void parseCommandLine(const std::vector<std::string>& args, ice_ridge_dem::CommandLine& cmd, bool allow_snapshots,
                      bool allow_checkpoints, const std::string& usage)
{
  using ice_ridge_dem::ConfigError;
  ice_ridge_dem::refuseRepeatedOptions(args);
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    if (args[k] == "--out")
    {
      cmd.out_dir = ice_ridge_dem::optionValue(args, k);
      if (cmd.out_dir.empty())
        throw ConfigError("command line", "--out", "needs a directory, found an empty string");
    }
    else if (args[k] == "--set")
      cmd.overrides.push_back(ice_ridge_dem::optionValue(args, k));
    else if (args[k] == "--snapshots" && allow_snapshots)
      cmd.snapshots = true;
    else if (args[k] == "--vtk")
      cmd.vtk = true;
    else if (args[k] == "--checkpoint-interval-s" && allow_checkpoints)
    {
      const std::string option = args[k];  // optionValue moves k on
      cmd.checkpoint_interval_s = ice_ridge_dem::parseNumberOption(option, ice_ridge_dem::optionValue(args, k), 0.0,
                                                                   ice_ridge_dem::kMaxCheckpointIntervalS);
    }
    else if (cmd.input.empty() && args[k].rfind("--", 0) != 0)
      cmd.input = args[k];
    else
      throw ConfigError("command line", args[k],
                        std::string(cmd.input.empty() || args[k].rfind("--", 0) == 0 ? "unknown argument"
                                                                                      : "a second input file") +
                            " (usage: " + usage + ")");
  }
  if (cmd.input.empty() || cmd.out_dir.empty())
    throw ConfigError("command line", cmd.input.empty() ? "" : "--out",
                      std::string(cmd.input.empty() ? "no input file" : "missing") + " (usage: " + usage + ")");
}
}  // namespace

int main(int argc, char** argv)
{
  const std::vector<std::string> args(argv + std::min(argc, 2), argv + argc);
  const std::string sub = argc >= 2 ? argv[1] : "";
  try
  {
    if (sub == "bench")
      return ice_ridge_dem::runBenchCommand(args);
    if (sub == "sweep")
      return ice_ridge_dem::runSweepCommand(args);
    if (sub == "calibrate")
      return ice_ridge_dem::runCalibrateCommand(args);
    if (sub == "resume")
      return ice_ridge_dem::runResumeCommand(args);
    ice_ridge_dem::CommandLine cmd;
    if (sub == "scene")
    {
      parseCommandLine(args, cmd, false, false, "ridge_dem scene SCENE.yaml --out DIR [--set key=value]... [--vtk]");
      return ice_ridge_dem::runSceneCommand(cmd);
    }
    if (sub == "punch")
    {
      parseCommandLine(args, cmd, true, true,
                       "ridge_dem punch CONFIG.yaml --out DIR [--set key=value]... [--snapshots] [--vtk] "
                       "[--checkpoint-interval-s T]");
      return ice_ridge_dem::runPunchCommand(cmd);
    }
    if (sub == "structure")
    {
      parseCommandLine(args, cmd, false, true,
                       "ridge_dem structure CONFIG.yaml --out DIR [--set key=value]... [--vtk] "
                       "[--checkpoint-interval-s T]");
      return ice_ridge_dem::runStructureCommand(cmd);
    }
    if (!sub.empty() && sub != "--help" && sub != "-h" && sub != "help")
    {
      std::fprintf(stderr, "ridge_dem: unknown subcommand '%s': expected scene, punch, structure, resume, sweep, "
                   "calibrate or bench ('ridge_dem --help' prints the usage)\n", sub.c_str());
      return ice_ridge_dem::kExitBadInput;
    }
  }
  catch (const ice_ridge_dem::ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem %s: %s\n", sub.c_str(), e.what());
    return ice_ridge_dem::kExitBadInput;
  }
  catch (const ice_ridge_dem::DirectoryInUse& e)  // refused before anything was written
  {
    std::fprintf(stderr, "ridge_dem %s: %s\n", sub.c_str(), e.what());
    return ice_ridge_dem::kExitBadInput;
  }
  catch (const std::bad_alloc&)
  {
    std::fprintf(stderr, "ridge_dem %s: out of memory: the run needs more than this machine gives it (a keel takes "
                 "about 2 KiB a block to pack and 1 KiB to step); make it smaller\n", sub.c_str());
    return ice_ridge_dem::kExitFailure;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "ridge_dem: %s\n", e.what());
    return ice_ridge_dem::kExitFailure;
  }
  // Asked for (--help): the usage on stdout, exit 0; no subcommand at all: on stderr, exit 2.
  const bool asked = !sub.empty();
  std::fputs(kUsage, asked ? stdout : stderr);
  return asked ? ice_ridge_dem::kExitOk : ice_ridge_dem::kExitBadInput;
}
