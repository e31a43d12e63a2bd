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

namespace
{
/// The lines of a keel file, its header checked and its last line ended; `fail` throws naming
/// the file and a line.
std::vector<std::string> keelFileLines(const std::string& path, const char* header)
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
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);)
    lines.push_back(line);
  if (lines.empty() || lines[0] != header)
    throw std::runtime_error(path + ": line 1: expected the header " + header);
  if (text.back() != '\n')
    throw std::runtime_error(path + ": line " + std::to_string(lines.size()) +
                             ": the file ends inside a line (truncated?): every row ends with a newline");
  return lines;
}

/// Why a loaded keel is not this spec's by its amount of ice ("" when it is): a thickness within
/// 25 % of geometry.keel.thickness_m (a packed keel misses it by at most about 15 %) and at least a
/// quarter of the ice that fills that thickness at packing.porosity_guess (the tiny test keel,
/// the loosest, has about half).
std::string checkKeelAmount(const PunchSpec& spec, const Keel& keel, const char* noun, const std::string& path)
{
  const double domain_area_m2 = keelDomainAreaM2(spec.geometry), target_m = spec.geometry.keel_thickness_m;
  const double solid_m3 = (1.0 - keel.porosity) * domain_area_m2 * keel.thickness_m;
  const double expected_solid_m3 = (1.0 - spec.porosity_guess) * domain_area_m2 * target_m;
  if (std::abs(keel.thickness_m - target_m) <= 0.25 * target_m && solid_m3 >= 0.25 * expected_solid_m3)
    return "";
  std::ostringstream what;
  what << path << ": its " << keel.blockCount() << " " << noun << " make a keel " << keel.thickness_m << " m thick of "
       << solid_m3 << " m^3 of ice, where geometry.keel.thickness_m = " << target_m << " m at packing.porosity_guess"
       << " needs " << expected_solid_m3 << " m^3 (a packed keel is within 25 % of the thickness and above a "
       << "quarter of the volume): rows are missing, or the keel was packed for another geometry";
  return what.str();
}

/// The comma-separated cells of a row (a trailing comma ends in an empty cell).
std::vector<std::string> cellsOf(const std::string& row_text)
{
  std::vector<std::string> cells;
  std::stringstream row(row_text);
  for (std::string cell; std::getline(row, cell, ',');)
    cells.push_back(cell);
  if (!row_text.empty() && row_text.back() == ',')
    cells.push_back("");
  return cells;
}
}  // namespace

std::vector<ParticleSpec> readPackingCsv(const std::string& path)
{
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
  };
  const std::vector<std::string> lines = keelFileLines(path, kPackingCsvHeader);

  std::vector<ParticleSpec> particles;
  std::vector<bool> id_seen(lines.size() - 1, false);
  for (std::size_t k = 1; k < lines.size(); ++k)
  {
    const std::size_t line = k + 1;
    const std::vector<std::string> cells = cellsOf(lines[k]);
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

std::vector<ClumpSpec> readSlabsCsv(const std::string& path, double density_kgpm3)
{
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
  };
  const std::vector<std::string> lines = keelFileLines(path, kSlabsCsvHeader);
  std::vector<ClumpSpec> slabs;
  std::vector<Vec3> centres_given;  // row by row
  std::vector<bool> id_seen(lines.size() - 1, false);
  for (std::size_t k = 1; k < lines.size(); ++k)
  {
    const std::size_t line = k + 1;
    const std::vector<std::string> cells = cellsOf(lines[k]);
    if (cells.size() != 16)
      fail(line, "expected 16 columns " + std::string(kSlabsCsvHeader) + ", found " + std::to_string(cells.size()));
    int slab_id = 0, id = 0;
    if (!parseWhole(cells[0], slab_id) || slab_id < 0)
      fail(line, "slab_id '" + cells[0] + "' is not an integer in [0, 2147483647]");
    if (!parseWhole(cells[1], id) || id < 0)
      fail(line, "id '" + cells[1] + "' is not an integer in [0, 2147483647]");
    double v[14] = {};
    for (int c = 0; c < 14; ++c)
      if (!parseWhole(cells[c + 2], v[c]) || !std::isfinite(v[c]))
        fail(line, "'" + cells[c + 2] + "' is not a finite number");
    const double radius_m = v[0];
    const Vec3 centre(v[1], v[2], v[3]), offset(v[4], v[5], v[6]), position(v[7], v[8], v[9]);
    const Quat orientation(v[10], v[11], v[12], v[13]);
    if (!(radius_m >= limits::kMinRadiusM && radius_m <= 100.0))
      fail(line, "radius_m " + cells[2] + " is outside the allowed range [0.0001, 100]");
    for (const Vec3* x : { &centre, &position })
      if (x->cwiseAbs().maxCoeff() > limits::kMaxCoordinateM)
        fail(line, "a coordinate is outside the allowed range [-100000, 100000] m");
    if (offset.cwiseAbs().maxCoeff() > 100.0)
      fail(line, "an offset is outside the allowed range [-100, 100] m");
    if (std::abs(orientation.norm() - 1.0) > 1e-9)
      fail(line, "the quaternion qw,qx,qy,qz is not of norm 1");
    if (static_cast<std::size_t>(id) >= id_seen.size())
      fail(line, "id " + cells[1] + " is not below the number of members, " + std::to_string(id_seen.size()) +
                     " (a packing numbers its members 0 to N-1): rows are missing");
    if (id_seen[static_cast<std::size_t>(id)])
      fail(line, "id " + cells[1] + " appears twice");
    id_seen[static_cast<std::size_t>(id)] = true;
    // A slab's rows run together, its slab_id the next one; each row repeats the slab's pose.
    if (slabs.empty() || slab_id != slabs.back().id)
    {
      if (slab_id != static_cast<int>(slabs.size()))
        fail(line, "slab_id " + cells[0] + " is not the next slab, " + std::to_string(slabs.size()) +
                       " (a packing numbers its slabs 0 to S-1, each slab's rows together)");
      ClumpSpec slab;
      slab.id = slab_id;
      slab.position_m = position;
      slab.orientation = orientation;
      slabs.push_back(slab);
    }
    else if (position != slabs.back().position_m || orientation.coeffs() != slabs.back().orientation.coeffs())
      fail(line, "slab " + cells[0] + "'s pose (slab_x_m .. qz) differs from its first row's");
    slabs.back().members.push_back(ClumpMemberSpec{ id, offset, radius_m });
    centres_given.push_back(centre);
  }
  // Each member's centre where its slab's pose puts its offset (to 1 um): a file edited in one
  // place but not in the other is refused. The mass properties are integrated as the packing did.
  std::size_t row = 2;
  for (ClumpSpec& slab : slabs)
  {
    slab.mass = clumpMassProperties(slab, density_kgpm3);
    const std::vector<Vec3> centres = clumpMemberCentresM(slab);
    for (std::size_t m = 0; m < centres.size(); ++m, ++row)
      if ((centres[m] - centres_given[row - 2]).norm() > 1e-6)
        fail(row, "the centre x_m,y_m,z_m is not where the slab's pose puts its offset");
  }
  return slabs;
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
  return checkKeelAmount(spec, describeKeel(spec, blocks), "blocks", path);
}

// The slabs' checks: each slab of the config's member count and member radius range, inside the
// domain and below the layer, no two slabs' members overlapping by more than 10 % of the smaller
// radius, and the keel's thickness and ice as for spheres.
std::string checkLoadedSlabKeel(const PunchSpec& spec, const std::vector<ClumpSpec>& slabs, const std::string& path)
{
  if (slabs.empty())
    return path + ": holds no slabs";
  const SlabShape& shape = *spec.slab_blocks;
  const double r_lo = 0.5 * shape.thickness_min_m - 1e-9, r_hi = 0.5 * shape.thickness_max_m + 1e-9;
  const PunchGeometry& g = spec.geometry;
  std::vector<ParticleSpec> spheres;
  std::vector<int> slab_of;
  for (const ClumpSpec& slab : slabs)
  {
    if (static_cast<int>(slab.members.size()) != shape.membersPerSlab())
      return path + ": slab " + std::to_string(slab.id) + " has " + std::to_string(slab.members.size()) +
             " members, packing.slab's " + std::to_string(shape.membersPerSlab());
    // A slab is one body of equal spheres: each member touching or overlapping another.
    for (std::size_t m = 0; m < slab.members.size(); ++m)
    {
      const ClumpMemberSpec& a = slab.members[m];
      if (a.radius_m != slab.members.front().radius_m)
        return path + ": slab " + std::to_string(slab.id) + " has members of different radii; a slab's members are "
                      "equal spheres";
      bool touches = slab.members.size() == 1;
      for (std::size_t n = 0; n < slab.members.size() && !touches; ++n)
        touches = n != m && (a.offset_m - slab.members[n].offset_m).norm() <= a.radius_m + slab.members[n].radius_m;
      if (!touches)
        return path + ": slab " + std::to_string(slab.id) + "'s member " + std::to_string(a.id) +
               " touches none of the others: a slab is one body";
    }
    const std::vector<Vec3> centres = clumpMemberCentresM(slab);
    for (std::size_t m = 0; m < centres.size(); ++m)
    {
      const double r = slab.members[m].radius_m, x = centres[m].x(), y = centres[m].y();
      if (r < r_lo || r > r_hi)
        return path + ": slab " + std::to_string(slab.id) + " has a member radius outside packing.slab's "
                      "[thickness_min_m, thickness_max_m] / 2";
      const double slack = 0.1 * r;
      const bool outside_plan = g.domain_box ? std::abs(x) + r > 0.5 * g.domain_box->length_m + slack ||
                                                   std::abs(y) + r > 0.5 * g.domain_box->width_m + slack
                                             : std::hypot(x, y) + r > g.domain_radius_m + slack;
      const bool outside = outside_plan ||
                           centres[m].z() + r > layerUndersideZM(spec) + slack ||
                           centres[m].z() - r < layerUndersideZM(spec) - 2.0 * g.keel_thickness_m;
      if (outside)
        return path + ": slab " + std::to_string(slab.id) + " lies outside the domain, above the layer's underside or "
                      "more than twice geometry.keel.thickness_m below it";
      ParticleSpec sphere;
      sphere.radius_m = r;
      sphere.position_m = centres[m];
      spheres.push_back(sphere);
      slab_of.push_back(slab.id);
    }
  }
  if (const std::optional<ParticleOverlap> deep = findDeepOverlap(spheres, &slab_of))  // a slab's own members overlap
    return path + ": slab " + std::to_string(slab_of[deep->second]) + " overlaps slab " +
           std::to_string(slab_of[deep->first]) + " by " + std::to_string(deep->overlap_m) +
           " m; blocks may overlap by at most 10 % of the smaller radius";
  return checkKeelAmount(spec, describeKeel(spec, {}, slabs), "slabs", path);
}

KeelFile readConfiguredKeel(const PunchConfig& config, const std::string& input)
{
  return readConfiguredKeel(config.spec, config.packing_file, input);
}

KeelFile readConfiguredKeel(const PunchSpec& spec, const std::string& packing_file, const std::string& input)
{
  if (packing_file.empty())
    return {};
  KeelFile loaded;
  try
  {
    if (spec.slab_blocks)
      loaded.slabs = readSlabsCsv(packing_file, spec.material.density_kgpm3);
    else
      loaded.blocks = readPackingCsv(packing_file);
  }
  catch (const std::runtime_error& e)
  {
    throw ConfigError(input, "packing.file", e.what());
  }
  const std::string problem = spec.slab_blocks ? checkLoadedSlabKeel(spec, loaded.slabs, packing_file)
                                               : checkLoadedKeel(spec, loaded.blocks, packing_file);
  if (!problem.empty())
    throw ConfigError(input, "packing.file", problem);
  return loaded;
}
}  // namespace ice_ridge_dem
