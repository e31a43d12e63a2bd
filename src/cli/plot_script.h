#pragma once

#include <string>
#include <vector>

namespace ice_ridge_dem
{
/// Runs a fixed matplotlib script with Debian's python3 (/usr/bin/python3 when it exists: a python3
/// earlier on PATH may lack matplotlib), its output discarded. The script is fixed text; the paths
/// and labels reach it only as arguments (sys.argv[1:]), never inside a script or a shell command
/// line. `pngs` are the files it writes. Returns "" on success, otherwise why not (no python3, no
/// matplotlib: a missing picture is a warning). A picture that cannot be written (a full disk, a
/// file size limit) is a failed output like any other: throws std::runtime_error "cannot write
/// PNG: No space left on device".
std::string runPlotScript(const char* script, const std::vector<std::string>& args,
                          const std::vector<std::string>& pngs);
}  // namespace ice_ridge_dem
