#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ice_ridge_dem
{
/// The value after option args[k] (advancing k to it); a missing one is a ConfigError.
const std::string& optionValue(const std::vector<std::string>& args, std::size_t& k);
/// The first option given twice in `args` ("--set KEY" for a key set twice by --set), or "" when
/// none is: a second value would otherwise silently win over the first.
std::string repeatedOption(const std::vector<std::string>& args);
/// "OPTION: given twice ..." for repeatedOption's answer, or "" when there is none.
std::string repeatedOptionError(const std::vector<std::string>& args);
/// Throws ConfigError "command line: OPTION: given twice ..." when repeatedOption finds one.
void refuseRepeatedOptions(const std::vector<std::string>& args);
/// Command-line values checked as the config's keys are: a bad one throws ConfigError
/// "command line: OPTION: what is allowed".
long parseIntegerOption(const std::string& option, const std::string& text, long lo, long hi);
double parseNumberOption(const std::string& option, const std::string& text, double lo, double hi);
/// A comma-separated list of distinct seeds, e.g. "1,2,3" (at most kMaxSweepSeeds).
std::vector<std::uint64_t> parseSeedsOption(const std::string& option, const std::string& text);
/// Default --jobs: as many jobs as the machine has cores for `threads_per_run` threads each.
int defaultJobs(int threads_per_run);
}  // namespace ice_ridge_dem
