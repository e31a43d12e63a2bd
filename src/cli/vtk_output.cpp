// ParaView output: VTK XML PolyData (raw appended binary) and a .pvd collection (vtk_output.h).
#include "vtk_output.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "ice_ridge_dem/engine/sphere.h"

#include "csv_writers.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the VTK files are written as LittleEndian");

namespace ice_ridge_dem
{
namespace
{
/// One DataArray of a piece: its section (PointData, CellData, Points, Verts, Lines, Polys), VTK
/// type name, components and the raw little-endian bytes.
struct Array
{
  std::string section, name, type;
  int components = 1;
  std::string bytes;
};

template <typename T>
void append(std::string& bytes, const T& value)
{
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}

template <typename T>
Array arrayOf(std::string section, std::string name, const char* type, int components, const std::vector<T>& values)
{
  Array a{ std::move(section), std::move(name), type, components, {} };
  a.bytes.reserve(values.size() * sizeof(T));
  for (const T& v : values)
    append(a.bytes, v);
  return a;
}

Array pointsArray(const std::vector<Vec3>& points_m)
{
  std::vector<double> xyz;
  xyz.reserve(3 * points_m.size());
  for (const Vec3& p : points_m)
    xyz.insert(xyz.end(), { p.x(), p.y(), p.z() });
  return arrayOf("Points", "Points", "Float64", 3, xyz);
}

/// A cell block (Verts, Lines or Polys) from each cell's point indices.
void addCells(std::vector<Array>& arrays, const std::string& section,
              const std::vector<std::vector<std::size_t>>& cells)
{
  std::vector<std::int64_t> connectivity, offsets;
  for (const auto& cell : cells)
  {
    for (const std::size_t k : cell)
      connectivity.push_back(static_cast<std::int64_t>(k));
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  arrays.push_back(arrayOf(section, "connectivity", "Int64", 1, connectivity));
  arrays.push_back(arrayOf(section, "offsets", "Int64", 1, offsets));
}

/// Writes one PolyData file: the XML header with each array's offset into the appended block,
/// then the block (each array preceded by its byte count, UInt64).
void writePolyData(const std::string& path, std::size_t points, const std::size_t (&cells)[3],
                   const std::vector<Array>& arrays)
{
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                    "  <PolyData>\n";
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfVerts=\"" + std::to_string(cells[0]) +
         "\" NumberOfLines=\"" + std::to_string(cells[1]) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(cells[2]) + "\">\n";
  std::uint64_t offset = 0;
  for (const char* section : { "PointData", "CellData", "Points", "Verts", "Lines", "Polys" })
  {
    std::string body;
    for (const Array& a : arrays)
    {
      if (a.section != section)
        continue;
      body += "        <DataArray type=\"" + a.type + "\" Name=\"" + a.name + "\" NumberOfComponents=\"" +
              std::to_string(a.components) + "\" format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
      offset += sizeof(std::uint64_t) + a.bytes.size();
    }
    if (!body.empty())
      xml += std::string("      <") + section + ">\n" + body + "      </" + section + ">\n";
  }
  xml += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string data;
  data.reserve(offset);
  for (const char* section : { "PointData", "CellData", "Points", "Verts", "Lines", "Polys" })
    for (const Array& a : arrays)
      if (a.section == section)
      {
        append(data, static_cast<std::uint64_t>(a.bytes.size()));
        data += a.bytes;
      }
  OutputFile file(path);
  std::fwrite(xml.data(), 1, xml.size(), file.get());
  std::fwrite(data.data(), 1, data.size(), file.get());
  std::fputs("\n  </AppendedData>\n</VTKFile>\n", file.get());
  file.close();
}

std::string sampleName(const char* kind, std::size_t index)
{
  char name[48];
  std::snprintf(name, sizeof name, "%s_%06zu.vtp", kind, index);
  return name;
}

constexpr const char* kKinds[] = { "blocks", "bonds", "geometry" };

void writeBlocks(const std::string& path, const World& world)
{
  const ParticleStore& p = world.particles();
  std::vector<Vec3> points;
  std::vector<std::int32_t> id;
  std::vector<double> radius, velocity, spin;
  std::vector<std::vector<std::size_t>> verts;
  for (const std::size_t i : world.addedOrder())  // the user's order, as particles.csv
  {
    verts.push_back({ points.size() });
    points.push_back(p.x_m[i]);
    id.push_back(p.id[i]);
    radius.push_back(p.radius_m[i]);
    velocity.insert(velocity.end(), { p.v_mps[i].x(), p.v_mps[i].y(), p.v_mps[i].z() });
    spin.insert(spin.end(), { p.omega_radps[i].x(), p.omega_radps[i].y(), p.omega_radps[i].z() });
  }
  std::vector<Array> arrays{ arrayOf("PointData", "id", "Int32", 1, id),
                             arrayOf("PointData", "radius_m", "Float64", 1, radius),
                             arrayOf("PointData", "velocity_mps", "Float64", 3, velocity),
                             arrayOf("PointData", "angular_velocity_radps", "Float64", 3, spin), pointsArray(points) };
  addCells(arrays, "Verts", verts);
  writePolyData(path, points.size(), { verts.size(), 0, 0 }, arrays);
}

void writeBonds(const std::string& path, const World& world)
{
  const ParticleStore& p = world.particles();
  std::vector<Vec3> points;
  std::vector<std::vector<std::size_t>> lines;
  std::vector<std::uint8_t> state;
  std::vector<std::int32_t> id_a, id_b;
  std::vector<double> damage, normal_force, shear_force, normal_moment, shear_moment;
  for (const BondRow& r : bondRows(world))
  {
    const Vec3& a = p.x_m[r.a];
    Vec3 b = a;
    if (!r.to_wall)
      b = p.x_m[r.b];
    else
    {
      const WallProximity prox = wallProximity(world.walls()[r.b], world.wallOffsetM(r.b), a);
      b = a - prox.distance_m * prox.normal;  // the centre's foot on the wall
    }
    lines.push_back({ points.size(), points.size() + 1 });
    points.push_back(a);
    points.push_back(b);
    state.push_back(static_cast<std::uint8_t>(r.state));
    id_a.push_back(p.id[r.a]);
    id_b.push_back(r.to_wall ? -1 : p.id[r.b]);
    damage.push_back(r.damage);
    normal_force.push_back(r.normal_force_n);
    shear_force.push_back(r.shear_force_n);
    normal_moment.push_back(r.normal_moment_nm);
    shear_moment.push_back(r.shear_moment_nm);
  }
  std::vector<Array> arrays{ arrayOf("CellData", "state", "UInt8", 1, state),
                             arrayOf("CellData", "damage", "Float64", 1, damage),
                             arrayOf("CellData", "normal_force_n", "Float64", 1, normal_force),
                             arrayOf("CellData", "shear_force_n", "Float64", 1, shear_force),
                             arrayOf("CellData", "normal_moment_nm", "Float64", 1, normal_moment),
                             arrayOf("CellData", "shear_moment_nm", "Float64", 1, shear_moment),
                             arrayOf("CellData", "id_a", "Int32", 1, id_a),
                             arrayOf("CellData", "id_b", "Int32", 1, id_b), pointsArray(points) };
  addCells(arrays, "Lines", lines);
  writePolyData(path, points.size(), { 0, lines.size(), 0 }, arrays);
}

void writeGeometry(const std::string& path, const World& world)
{
  const GeometrySurfaces g = geometrySurfaces(world);
  std::vector<std::int32_t> wall(g.face_wall.begin(), g.face_wall.end());
  std::vector<Array> arrays{ arrayOf("CellData", "wall", "Int32", 1, wall), pointsArray(g.vertices_m) };
  addCells(arrays, "Polys", g.faces);
  writePolyData(path, g.vertices_m.size(), { 0, 0, g.faces.size() }, arrays);
}

/// Two unit vectors that with `axis` make a right-handed frame.
std::pair<Vec3, Vec3> frameAbout(const Vec3& axis)
{
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = axis.cross(helper).normalized();
  return { u, axis.cross(u) };
}
}  // namespace

GeometrySurfaces geometrySurfaces(const World& world, int segments)
{
  GeometrySurfaces g;
  const ParticleStore& p = world.particles();
  // The blocks' extent: what planes and cylinders are drawn over.
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 low(inf, inf, inf), high(-inf, -inf, -inf);
  double largest_radius_m = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x_m[i].allFinite())
    {
      low = low.cwiseMin(p.x_m[i]);
      high = high.cwiseMax(p.x_m[i]);
      largest_radius_m = std::max(largest_radius_m, p.radius_m[i]);
    }
  if (!(low.x() <= high.x()))
    low = high = Vec3::Zero();
  low -= Vec3::Constant(largest_radius_m);
  high += Vec3::Constant(largest_radius_m);
  // The extent of the blocks' box along a unit direction from `origin`.
  const auto span = [&](const Vec3& origin, const Vec3& direction) {
    double a = inf, b = -inf;
    for (int corner = 0; corner < 8; ++corner)
    {
      const Vec3 c((corner & 1) ? high.x() : low.x(), (corner & 2) ? high.y() : low.y(),
                   (corner & 4) ? high.z() : low.z());
      const double s = (c - origin).dot(direction);
      a = std::min(a, s);
      b = std::max(b, s);
    }
    return std::pair<double, double>(a, b);
  };
  const double domain_m = domainRadiusM(world.walls());  // rings are clipped to it

  const auto circle = [&](const Vec3& centre, const Vec3& u, const Vec3& v, double radius_m) {
    const std::size_t first = g.vertices_m.size();
    for (int k = 0; k < segments; ++k)
    {
      const double phi = 2.0 * kPi * k / segments;
      g.vertices_m.push_back(centre + radius_m * (std::cos(phi) * u + std::sin(phi) * v));
    }
    return first;
  };
  const auto face = [&](std::vector<std::size_t> vertices, int wall) {
    g.faces.push_back(std::move(vertices));
    g.face_wall.push_back(wall);
  };
  // The band of quads between two circles of `segments` vertices each.
  const auto band = [&](std::size_t a, std::size_t b, int wall) {
    for (int k = 0; k < segments; ++k)
    {
      const std::size_t next = static_cast<std::size_t>((k + 1) % segments);
      face({ a + k, a + next, b + next, b + k }, wall);
    }
  };
  const auto disk = [&](std::size_t a, int wall) {
    std::vector<std::size_t> polygon;
    for (int k = 0; k < segments; ++k)
      polygon.push_back(a + k);
    face(std::move(polygon), wall);
  };

  for (std::size_t w = 0; w < world.walls().size(); ++w)
  {
    const WallSpec& wall = world.walls()[w];
    const int index = static_cast<int>(w);
    const Vec3 origin = wall.point_m + world.wallOffsetM(w);
    const auto [u, v] = frameAbout(wall.axis);
    switch (wall.type)
    {
      case WallType::Plane:
      {
        const auto [u0, u1] = span(origin, u);
        const auto [v0, v1] = span(origin, v);
        const std::size_t first = g.vertices_m.size();
        for (const auto& [a, b] : { std::pair(u0, v0), std::pair(u1, v0), std::pair(u1, v1), std::pair(u0, v1) })
          g.vertices_m.push_back(origin + a * u + b * v);
        face({ first, first + 1, first + 2, first + 3 }, index);
        break;
      }
      case WallType::Cylinder:
      {
        const auto [z0, z1] = span(origin, wall.axis);
        const std::size_t bottom = circle(origin + z0 * wall.axis, u, v, wall.radius_m);
        const std::size_t top = circle(origin + z1 * wall.axis, u, v, wall.radius_m);
        band(bottom, top, index);
        break;
      }
      case WallType::Ring:
      {
        const double outer_m = std::min(wall.radius_m, domain_m), inner_m = wall.inner_radius_m;
        const Vec3 base = origin + wall.bottom_m * wall.axis, cap = origin + wall.top_m * wall.axis;
        const std::size_t outer_bottom = circle(base, u, v, outer_m), outer_top = circle(cap, u, v, outer_m);
        band(outer_bottom, outer_top, index);
        if (inner_m > 0.0)
        {
          const std::size_t inner_bottom = circle(base, u, v, inner_m), inner_top = circle(cap, u, v, inner_m);
          band(inner_top, inner_bottom, index);
          band(inner_bottom, outer_bottom, index);
          band(outer_top, inner_top, index);
        }
        else
        {
          disk(outer_bottom, index);
          disk(outer_top, index);
        }
        break;
      }
    }
  }
  return g;
}

VtkSeries::VtkSeries(std::string dir) : dir_(std::move(dir))
{
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error("cannot create the VTK directory " + dir_ + ": " +
                             (ec ? ec.message() : std::string("a file of that name exists")));
}

void VtkSeries::clear() const
{
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec))
  {
    const std::string name = entry.path().filename().string();
    const bool ours = name == "run.pvd" || (entry.path().extension() == ".vtp" &&
                                            std::any_of(std::begin(kKinds), std::end(kKinds), [&](const char* kind) {
                                              return name.rfind(std::string(kind) + "_", 0) == 0;
                                            }));
    if (ours)
      std::filesystem::remove(entry.path(), ec);
  }
}

void VtkSeries::write(std::size_t index, const World& world)
{
  first_written_ = std::min(first_written_, index);
  writeBlocks(dir_ + "/" + sampleName("blocks", index), world);
  writeBonds(dir_ + "/" + sampleName("bonds", index), world);
  writeGeometry(dir_ + "/" + sampleName("geometry", index), world);
}

bool VtkSeries::hasSample(std::size_t index) const
{
  std::error_code ec;
  return std::all_of(std::begin(kKinds), std::end(kKinds), [&](const char* kind) {
    return std::filesystem::is_regular_file(dir_ + "/" + sampleName(kind, index), ec);
  });
}

std::size_t VtkSeries::writeCollection(const std::vector<double>& times_s) const
{
  std::size_t missing = 0;
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                    "  <Collection>\n";
  char line[160];
  for (std::size_t k = 0; k < times_s.size(); ++k)
  {
    // Only the sets of a process before (a resumed run's) are looked for on disk; this one's
    // were written by write(), which throws when it cannot.
    if (k < first_written_ && !hasSample(k))
    {
      ++missing;
      continue;
    }
    for (int part = 0; part < 3; ++part)
    {
      std::snprintf(line, sizeof line, "    <DataSet timestep=\"%.9g\" group=\"\" part=\"%d\" file=\"%s\"/>\n",
                    times_s[k], part, sampleName(kKinds[part], k).c_str());
      xml += line;
    }
  }
  xml += "  </Collection>\n</VTKFile>\n";
  writeTextFile(dir_ + "/run.pvd", xml);
  return missing;
}
}  // namespace ice_ridge_dem
