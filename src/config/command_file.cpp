#include "ice_ridge_dem/config/command_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/file_read.h"

namespace ice_ridge_dem
{
namespace
{
/// The whole of `text` as a double, or false ("1.5e" or "1.5x" are not numbers).
bool parseWhole(const std::string& text, double& value)
{
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, value);
  return !text.empty() && r.ec == std::errc() && r.ptr == end;
}
}  // namespace

std::vector<VelocityCommand> readCommandCsv(const std::string& path, double max_speed_mps)
{
  if (const std::string why = whyNotReadable(path, kMaxCommandFileBytes); !why.empty())
    throw std::runtime_error("cannot read command file " + path + ": " + why);
  std::string text;
  try
  {
    text = readRegularFile(path, kMaxCommandFileBytes);
  }
  catch (const FileReadError& e)
  {
    throw std::runtime_error(std::string("cannot read command file (") + e.what() + ")");
  }
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
  };
  std::istringstream stream(text);
  std::string line;
  if (!std::getline(stream, line) || line != kCommandCsvHeader)
    fail(1, std::string("expected the header ") + kCommandCsvHeader);
  if (text.back() != '\n')
    fail(1 + static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
         "the file ends inside a line (truncated?): every row ends with a newline");
  std::vector<VelocityCommand> commands;
  for (std::size_t number = 2; std::getline(stream, line); ++number)
  {
    const std::size_t comma = line.find(',');
    VelocityCommand c;
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos ||
        !parseWhole(line.substr(0, comma), c.time_s) || !parseWhole(line.substr(comma + 1), c.velocity_mps))
      fail(number, "expected two numbers time_s,velocity_mps, found '" + line.substr(0, 80) + "'");
    if (!std::isfinite(c.time_s) || c.time_s < 0.0)
      fail(number, "time_s must be a finite number >= 0");
    if (!commands.empty() && c.time_s < commands.back().time_s)
      fail(number, "time_s goes back (the rows must be in order of time)");
    if (auto what = outsideRange("velocity_mps", c.velocity_mps, Range::closed(-max_speed_mps, max_speed_mps)))
      fail(number, *what);
    commands.push_back(c);
  }
  return commands;
}

std::string commandCsvRow(const VelocityCommand& c)
{
  char row[64];
  std::snprintf(row, sizeof row, "%.17g,%.17g\n", c.time_s, c.velocity_mps);
  return row;
}

void writeCommandCsv(std::FILE* out, const std::vector<VelocityCommand>& commands)
{
  std::fprintf(out, "%s\n", kCommandCsvHeader);
  for (const VelocityCommand& c : commands)
    std::fputs(commandCsvRow(c).c_str(), out);
}
}  // namespace ice_ridge_dem
