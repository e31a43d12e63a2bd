#pragma once

#include <string>
#include <vector>

namespace ice_ridge_dem
{
/// Runs a program with exactly these arguments, no shell between (a path with quotes, `;` or `$`
/// is passed as it is), optionally in another working directory and with its output discarded.
/// Returns its exit code, 128 + the signal when one ended it, 127 when it could not be started.
int runProgram(const std::vector<std::string>& argv, const std::string& working_dir = "", bool quiet = false);
}  // namespace ice_ridge_dem
