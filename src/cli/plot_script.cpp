#include "plot_script.h"

#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include "process.h"

namespace ice_ridge_dem
{
namespace
{
/// Run before every script: an OSError escaping it (savefig on a full disk) exits with 64 + its
/// errno, which tells a write failure from a missing matplotlib (an ImportError, exit 1).
constexpr const char* kPrelude = R"PY(
import os, sys
def _exit_on_write_error(kind, value, trace):
    if issubclass(kind, OSError) and value.errno and 0 < value.errno < 128:
        os._exit(64 + value.errno)
    sys.__excepthook__(kind, value, trace)
sys.excepthook = _exit_on_write_error
)PY";
constexpr int kWriteErrorBase = 64;
}  // namespace

std::string runPlotScript(const char* script, const std::vector<std::string>& args,
                          const std::vector<std::string>& pngs)
{
  const std::string python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  std::vector<std::string> argv = { python, "-c", std::string(kPrelude) + script };
  argv.insert(argv.end(), args.begin(), args.end());
  const int code = runProgram(argv, "", true);
  if (code == 127)
    return "cannot run " + python;
  if (code > kWriteErrorBase && code < kWriteErrorBase + 128)
  {
    std::string names;
    for (const std::string& png : pngs)
      names += (names.empty() ? "" : " or ") + png;
    throw std::runtime_error("cannot write " + names + ": " + std::strerror(code - kWriteErrorBase));
  }
  if (code != 0)
    return python + " with matplotlib failed (apt-get install python3-matplotlib)";
  return "";
}
}  // namespace ice_ridge_dem
