#include "cli_options.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <thread>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "sweep_plan.h"

namespace ice_ridge_dem
{
const std::string& optionValue(const std::vector<std::string>& args, std::size_t& k)
{
  if (k + 1 >= args.size())
    throw ConfigError("command line", args[k], "needs a value");
  return args[++k];
}

namespace
{
const char* const kGivenTwice = "given twice; give it once (the second value would replace the first)";
}  // namespace

std::string repeatedOption(const std::vector<std::string>& args)
{
  std::set<std::string> options, keys;
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    const std::string& arg = args[k];
    if (arg == "--set" && k + 1 < args.size())
    {
      const std::string& item = args[++k];
      const std::string key = item.substr(0, item.find('='));
      if (!keys.insert(key).second)
        return "--set " + key;
    }
    else if (arg.size() > 2 && arg.rfind("--", 0) == 0 && !options.insert(arg).second)
      return arg;
  }
  return "";
}

std::string repeatedOptionError(const std::vector<std::string>& args)
{
  const std::string option = repeatedOption(args);
  return option.empty() ? "" : option + ": " + kGivenTwice;
}

void refuseRepeatedOptions(const std::vector<std::string>& args)
{
  if (const std::string option = repeatedOption(args); !option.empty())
    throw ConfigError("command line", option, kGivenTwice);
}

long parseIntegerOption(const std::string& option, const std::string& text, long lo, long hi)
{
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  // (strtol skips leading blanks: " 0" would pass, "0 " not)
  const bool blank_first = !text.empty() && std::isspace(static_cast<unsigned char>(text.front()));
  if (text.empty() || blank_first || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw ConfigError("command line", option,
                      "'" + text + "' is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

double parseNumberOption(const std::string& option, const std::string& text, double lo, double hi)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool blank_first = !text.empty() && std::isspace(static_cast<unsigned char>(text.front()));
  if (text.empty() || blank_first || *end != '\0' || !std::isfinite(v) || !(v > lo) || v > hi)
  {
    std::ostringstream range;
    range << "(" << lo << ", " << hi << "]";
    throw ConfigError("command line", option, "'" + text + "' is not a number in " + range.str());
  }
  return v;
}

std::vector<std::uint64_t> parseSeedsOption(const std::string& option, const std::string& text)
{
  std::vector<std::uint64_t> seeds;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
  {
    const auto seed = static_cast<std::uint64_t>(parseIntegerOption(option, item, 0, kMaxSeed));
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
      throw ConfigError("command line", option, "seed " + item + " is listed twice");
    seeds.push_back(seed);
  }
  if (seeds.empty() || seeds.size() > static_cast<std::size_t>(kMaxSweepSeeds))
    throw ConfigError("command line", option, "give 1 to " + std::to_string(kMaxSweepSeeds) + " seeds, e.g. 1,2,3");
  return seeds;
}

int defaultJobs(int threads_per_run)
{
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, threads_per_run));
}
}  // namespace ice_ridge_dem
