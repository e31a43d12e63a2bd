#include "packing_io.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "csv_writers.h"
#include "ice_ridge_dem/config/limits.h"

namespace ice_ridge_dem
{
namespace
{
constexpr const char* kHeader = "id,radius_m,x_m,y_m,z_m";

/// The whole of `text` as a number, or nothing ("1.5e" or "1.5x" are not numbers).
template <typename Number>
bool parseWhole(const std::string& text, Number& value)
{
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, value);
  return !text.empty() && r.ec == std::errc() && r.ptr == end;
}
}  // namespace

void writePackingCsv(const std::string& path, const std::vector<ParticleSpec>& particles)
{
  OutputFile out(path);
  std::fprintf(out.get(), "%s\n", kHeader);
  for (const ParticleSpec& p : particles)
    std::fprintf(out.get(), "%d,%.17g,%.17g,%.17g,%.17g\n", p.id, p.radius_m, p.position_m.x(), p.position_m.y(),
                 p.position_m.z());
  out.close();
}

std::vector<ParticleSpec> readPackingCsv(const std::string& path)
{
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error("cannot read packing file " + path + ": it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read packing file " + path);
  std::stringstream content;
  content << in.rdbuf();
  const std::string text = content.str();
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(path + ": line " + std::to_string(line) + ": " + what);
  };
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);)
    lines.push_back(line);
  if (lines.empty() || lines[0] != kHeader)
    fail(1, std::string("expected the header ") + kHeader);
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
}  // namespace ice_ridge_dem
