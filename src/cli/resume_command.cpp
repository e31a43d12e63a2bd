// ridge_dem resume DIR: a punch or structure run continued from its latest checkpoint in DIR.
#include <cstdio>
#include <filesystem>

#include "cli_options.h"
#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "run_job.h"

namespace ice_ridge_dem
{
int runResumeCommand(const std::vector<std::string>& args)
{
  std::string dir;
  double interval_s = 0.0;
  refuseRepeatedOptions(args);
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    if (args[k] == "--checkpoint-interval-s")
    {
      const std::string option = args[k];  // optionValue moves k on
      interval_s = parseNumberOption(option, optionValue(args, k), 0.0, kMaxCheckpointIntervalS);
    }
    else if (dir.empty() && args[k].rfind("--", 0) != 0)
      dir = args[k];
    else
      throw ConfigError("command line", args[k], "unknown argument (expected: resume DIR [--checkpoint-interval-s T])");
  }
  if (dir.empty())
    throw ConfigError("command line", "", "expected: resume DIR [--checkpoint-interval-s T]");
  const std::string path = checkpointPath(dir);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
  {
    std::fprintf(stderr, "ridge_dem resume: %s: no checkpoint (%s is written by ridge_dem punch or structure --checkpoint-interval-s "
                 "and removed when the run ends)\n", dir.c_str(), path.c_str());
    return kExitBadInput;
  }
  if (std::filesystem::is_directory(path, ec))
  {
    std::fprintf(stderr, "ridge_dem resume: %s: cannot resume: a directory, not a checkpoint file\n", path.c_str());
    return kExitBadInput;
  }
  // The directory locked first: another ridge_dem writing it (a punch, a second resume) is
  // refused before its checkpoint is read.
  std::unique_ptr<OutputSet> outputs;
  ResumedRun resumed;
  try
  {
    outputs = std::make_unique<OutputSet>(dir, runOutputNames(Scenario::Punch), "ridge_dem resume " + dir);
    resumed = resumeRun(readCheckpointFile(path), path);
  }
  catch (const StateError& e)
  {
    std::fprintf(stderr, "ridge_dem resume: %s: cannot resume: %s\n", path.c_str(), e.what());
    return kExitBadInput;
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem resume: cannot resume: %s\n", e.what());
    return kExitBadInput;
  }
  RunJob& job = resumed.job;
  job.out_dir = dir;
  if (interval_s > 0.0)
    job.checkpoint_interval_s = interval_s;
  const DrivenRun& run = *resumed.run;
  std::fprintf(stderr, "ridge_dem resume: %s: the run of %s from step %llu (t = %.4g s, d = %.4g m)\n", dir.c_str(),
               job.input.c_str(), static_cast<unsigned long long>(run.world().stepCount()), run.world().timeS(),
               run.displacementM());
  outputs->setNames(runOutputNames(job.config.scenario()));
  return finishRun(job, *resumed.run, resumed.snapshots, *outputs, "ridge_dem resume");
}
}  // namespace ice_ridge_dem
