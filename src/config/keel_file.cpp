#include "ice_ridge_dem/config/keel_file.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "ice_ridge_dem/config/limits.h"
#include "ice_ridge_dem/config/scene_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/file_read.h"

namespace ice_ridge_dem
{
namespace
{
/// The whole of `text` as a number, or nothing ("1.5e" or "1.5x" are not numbers).
template <typename Number>
bool parseWhole(const std::string& text, Number& value)
{
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, value);
  return !text.empty() && r.ec == std::errc() && r.ptr == end;
}
}  // namespace

std::vector<ParticleSpec> readPackingCsv(const std::string& path)
{
  if (const std::string why = whyNotReadable(path, file_bounds::kKeel); !why.empty())
    throw std::runtime_error("cannot read packing file " + path + ": " + (why == "is a directory, not a file" ? "it is a directory" : why));
  std::string text;
  try
  {
    text = readRegularFile(path, file_bounds::kKeel);
  }
  catch (const FileReadError& e)
  {
    throw std::runtime_error(std::string("cannot read packing file (") + e.what() + ")");
  }
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
  };
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);)
    lines.push_back(line);
  if (lines.empty() || lines[0] != kPackingCsvHeader)
    fail(1, std::string("expected the header ") + kPackingCsvHeader);
  if (text.back() != '\n')
    fail(lines.size(), "the file ends inside a line (truncated?): every row ends with a newline");

  std::vector<ParticleSpec> particles;
  std::vector<bool> id_seen(lines.size() - 1, false);
  for (std::size_t k = 1; k < lines.size(); ++k)
  {
    const std::size_t line = k + 1;
    std::vector<std::string> cells;
    std::stringstream row(lines[k]);
    for (std::string cell; std::getline(row, cell, ',');)
      cells.push_back(cell);
    if (!lines[k].empty() && lines[k].back() == ',')
      cells.push_back("");
    if (cells.size() != 5)
      fail(line, "expected 5 columns id,radius_m,x_m,y_m,z_m, found " + std::to_string(cells.size()));
    ParticleSpec p;
    double values[4] = {};
    if (!parseWhole(cells[0], p.id) || p.id < 0)
      fail(line, "id '" + cells[0] + "' is not an integer in [0, 2147483647]");
    for (int c = 0; c < 4; ++c)
      if (!parseWhole(cells[c + 1], values[c]) || !std::isfinite(values[c]))
        fail(line, "'" + cells[c + 1] + "' is not a finite number");
    p.radius_m = values[0];
    p.position_m = Vec3(values[1], values[2], values[3]);
    if (!(p.radius_m >= limits::kMinRadiusM && p.radius_m <= 100.0))
      fail(line, "radius_m " + cells[1] + " is outside the allowed range [0.0001, 100]");
    if (p.position_m.cwiseAbs().maxCoeff() > limits::kMaxCoordinateM)
      fail(line, "a coordinate is outside the allowed range [-100000, 100000] m");
    if (static_cast<std::size_t>(p.id) >= id_seen.size())
      fail(line, "id " + cells[0] + " is not below the number of blocks, " + std::to_string(id_seen.size()) +
                     " (a packing numbers its blocks 0 to N-1): rows are missing");
    if (id_seen[static_cast<std::size_t>(p.id)])
      fail(line, "id " + cells[0] + " appears twice");
    id_seen[static_cast<std::size_t>(p.id)] = true;
    particles.push_back(p);
  }
  return particles;  // N rows with distinct ids below N: every id 0 .. N-1 once
}

// The engine's checks, then no two blocks overlapping by more than 10 % of the smaller radius
// (coincident centres included), no block deeper than twice the keel's thickness below the
// layer, a thickness within 25 % of geometry.keel.thickness_m (a packed keel misses it by at most
// about 15 %), and at least a quarter of the ice that fills that thickness at
// packing.porosity_guess (the tiny test keel, the loosest, has about half). A few rows lost from
// the end of the file pass these checks; a truncated line does not.
std::string checkLoadedKeel(const PunchSpec& spec, const std::vector<ParticleSpec>& blocks, const std::string& path)
{
  if (const std::string problem = checkKeelBlocks(spec, blocks); !problem.empty())
    return path + ": " + problem;
  const auto line = [&](std::size_t k) { return path + ": line " + std::to_string(k + 2) + ": "; };
  std::ostringstream what;
  if (const std::optional<ParticleOverlap> deep = findDeepOverlap(blocks))
  {
    what << line(deep->second) << "block " << blocks[deep->second].id << " overlaps block "
         << blocks[deep->first].id << " (line " << deep->first + 2 << ") by " << deep->overlap_m
         << " m; blocks may overlap by at most 10 % of the smaller radius";
    return what.str();
  }
  const double target_m = spec.geometry.keel_thickness_m, deepest_z_m = layerUndersideZM(spec) - 2.0 * target_m;
  for (std::size_t k = 0; k < blocks.size(); ++k)
    if (blocks[k].position_m.z() - blocks[k].radius_m < deepest_z_m)
    {
      what << line(k) << "block " << blocks[k].id << " at z = " << blocks[k].position_m.z()
           << " m lies more than twice geometry.keel.thickness_m (" << target_m << " m) below the layer";
      return what.str();
    }
  const Keel keel = describeKeel(spec, blocks);
  const double domain_area_m2 = keelDomainAreaM2(spec.geometry);
  const double solid_m3 = (1.0 - keel.porosity) * domain_area_m2 * keel.thickness_m;
  const double expected_solid_m3 = (1.0 - spec.porosity_guess) * domain_area_m2 * target_m;
  if (std::abs(keel.thickness_m - target_m) > 0.25 * target_m || solid_m3 < 0.25 * expected_solid_m3)
  {
    what << path << ": its " << blocks.size() << " blocks make a keel " << keel.thickness_m << " m thick of "
         << solid_m3 << " m^3 of ice, where geometry.keel.thickness_m = " << target_m << " m at packing.porosity_guess"
         << " needs " << expected_solid_m3 << " m^3 (a packed keel is within 25 % of the thickness and above a "
         << "quarter of the volume): rows are missing, or the keel was packed for another geometry";
    return what.str();
  }
  return "";
}

std::vector<ParticleSpec> readConfiguredKeel(const PunchConfig& config, const std::string& input)
{
  return readConfiguredKeel(config.spec, config.packing_file, input);
}

std::vector<ParticleSpec> readConfiguredKeel(const PunchSpec& spec, const std::string& packing_file,
                                             const std::string& input)
{
  if (packing_file.empty())
    return {};
  std::vector<ParticleSpec> loaded;
  try
  {
    loaded = readPackingCsv(packing_file);
  }
  catch (const std::runtime_error& e)
  {
    throw ConfigError(input, "packing.file", e.what());
  }
  if (const std::string problem = checkLoadedKeel(spec, loaded, packing_file); !problem.empty())
    throw ConfigError(input, "packing.file", problem);
  return loaded;
}
}  // namespace ice_ridge_dem
