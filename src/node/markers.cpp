// rviz markers of the node (~markers, ~section/markers): the blocks, the bonds and the geometry.
#include "markers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ice_ridge_dem/engine/sphere.h"

#include "conversions.h"

namespace ice_ridge_dem::node
{
namespace
{
geometry_msgs::Point point(const Vec3& v)
{
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f)
{
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}
}  // namespace

namespace
{
using visualization_msgs::Marker;

const std_msgs::ColorRGBA kBlockColour = color(0.75f, 0.88f, 1.0f, 0.9f);
const std_msgs::ColorRGBA kSectionBlockColour = color(0.75f, 0.88f, 1.0f, 0.3f);  // translucent: the bonds show
const std_msgs::ColorRGBA kIceColour = color(0.85f, 0.9f, 0.95f, 0.35f);
const std_msgs::ColorRGBA kWallColour = color(0.5f, 0.5f, 0.5f, 0.5f);
const std_msgs::ColorRGBA kIndenterColour = color(0.9f, 0.4f, 0.1f, 0.9f);
/// Line widths, m: a broken bond is drawn wider, so that the cone of failures stands out.
constexpr double kBondWidthM = 0.03, kBrokenBondWidthM = 0.05;

/// rviz refuses a list marker without points (an error, and the list it showed stays on screen):
/// an empty one is sent as DELETE of its id instead.
void deleteIfEmpty(Marker& m)
{
  if (m.points.empty())
    m.action = Marker::DELETE;
}

Marker marker(const std_msgs::Header& header, const std::string& ns, int id, int32_t type)
{
  Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

/// The colour of clump `c`'s members: one of eight shades of ice around the blocks' colour, so
/// that each slab stands out from its neighbours (the same clump, the same shade, every frame).
/// Blues, greys and lilacs only: none near the bonds' green, yellow or red.
std_msgs::ColorRGBA clumpColour(int c, float alpha)
{
  static const float shades[8][3] = { { 0.55f, 0.75f, 1.0f }, { 0.85f, 0.92f, 1.0f }, { 0.6f, 0.68f, 0.88f },
                                      { 0.72f, 0.7f, 0.95f }, { 0.74f, 0.83f, 0.94f }, { 0.88f, 0.84f, 0.96f },
                                      { 0.48f, 0.62f, 0.84f }, { 0.8f, 0.88f, 0.98f } };
  // A multiplicative hash, so that neighbouring clumps (often consecutive indices) differ.
  const unsigned k = (static_cast<unsigned>(c) * 2654435761u) >> 29;
  return color(shades[k][0], shades[k][1], shades[k][2], alpha);
}

/// The blocks `keep` accepts as SPHERE_LISTs binned by radius (one marker per bin, always all
/// bins, so that an emptied bin is cleared in rviz: deleted). With clumps, every point has its
/// colour: a clump's members its shade (clumpColour), free spheres `colour`.
template <typename Keep>
void addBlocks(visualization_msgs::MarkerArray& out, const ParticleStore& p, const Keep& keep,
               const std_msgs::Header& header, const std::string& ns, const std_msgs::ColorRGBA& colour, int bins)
{
  double r_min = 1e9, r_max = 0.0;
  for (double r : p.radius_m)
  {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  const bool clumps = std::any_of(p.clump_index.begin(), p.clump_index.end(), [](int c) { return c >= 0; });
  const double width = bins > 0 && r_max > r_min ? (r_max - r_min) / bins : 1.0;
  for (int bin = 0; bin < bins; ++bin)
  {
    Marker m = marker(header, ns, bin, Marker::SPHERE_LIST);
    m.scale.x = m.scale.y = m.scale.z = 2.0 * (r_min + (bin + 0.5) * width);
    m.color = colour;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      const int b = std::min(bins - 1, static_cast<int>((p.radius_m[i] - r_min) / width));
      if (b != bin || !p.x_m[i].allFinite() || !keep(p.x_m[i]))
        continue;
      m.points.push_back(point(p.x_m[i]));
      if (clumps)
        m.colors.push_back(p.clump_index[i] >= 0 ? clumpColour(p.clump_index[i], colour.a) : colour);
    }
    deleteIfEmpty(m);
    out.markers.push_back(m);
  }
}

/// The bonds whose both ends `keep` accepts as three LINE_LISTs of one colour each (ids 0, 1, 2:
/// intact green, softening yellow, broken red where they broke; no per-vertex colours, 48
/// bytes a bond instead of 80). Intact and softening: the pair bonds between block centres.
template <typename Keep>
void addBonds(visualization_msgs::MarkerArray& out, const World& world, const std::vector<BondPlace>& broken,
              const Keep& keep, const std_msgs::Header& header, const std::string& ns)
{
  Marker lines[3];
  const std_msgs::ColorRGBA colours[3] = { color(0.1f, 0.8f, 0.2f), color(1.0f, 0.85f, 0.0f), color(0.9f, 0.1f, 0.1f) };
  for (int k = 0; k < 3; ++k)
  {
    lines[k] = marker(header, ns, k, Marker::LINE_LIST);
    lines[k].scale.x = k == 2 ? kBrokenBondWidthM : kBondWidthM;
    lines[k].color = colours[k];
  }
  const auto add_line = [&](Marker& m, const Vec3& a, const Vec3& b) {
    if (!a.allFinite() || !b.allFinite() || !keep(a) || !keep(b))
      return;
    m.points.push_back(point(a));
    m.points.push_back(point(b));
  };
  const ParticleStore& p = world.particles();
  const BondTable& pairs = world.pairBonds();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    add_line(lines[pairs.state[k] == BondStatus::Softening ? 1 : 0], p.x_m[pairs.i[k]], p.x_m[pairs.j[k]]);
  for (const BondPlace& place : broken)
    add_line(lines[2], place.a_m, place.b_m);
  for (Marker& m : lines)
  {
    deleteIfEmpty(m);
    out.markers.push_back(std::move(m));
  }
}

/// A wall as the markers draw it, about the z axis, at its place now: the domain wall (from the
/// bottom of the lowest block to the top of the rings, the layer's freeboard), a ring with its
/// hole (the consolidated layer, clipped to the domain wall: the engine's ring reaches beyond it)
/// or a disk (the indenter). Planes are not drawn.
struct DrawnWall
{
  enum class Kind
  {
    DomainWall,
    Ring,
    Disk,
  } kind = Kind::Disk;
  double inner_m = 0.0, outer_m = 0.0, bottom_m = 0.0, top_m = 0.0;
  double x_m = 0.0, y_m = 0.0;  ///< of the axis now
};

std::vector<DrawnWall> drawnWalls(const World& world)
{
  constexpr double inf = std::numeric_limits<double>::infinity();
  double top_m = -inf, bottom_m = inf;
  const double domain_m = domainRadiusM(world.walls());
  std::vector<DrawnWall> drawn;
  for (std::size_t w = 0; w < world.walls().size(); ++w)
  {
    const WallSpec& wall = world.walls()[w];
    if (wall.type != WallType::Ring)
      continue;
    const Vec3 axis = wall.point_m + world.wallOffsetM(w);
    const double z = axis.z();
    drawn.push_back({ wall.inner_radius_m > 0.0 ? DrawnWall::Kind::Ring : DrawnWall::Kind::Disk, wall.inner_radius_m,
                      wall.radius_m, z + wall.bottom_m, z + wall.top_m, axis.x(), axis.y() });
    top_m = std::max(top_m, drawn.back().top_m);
    bottom_m = std::min(bottom_m, drawn.back().bottom_m);
  }
  const ParticleStore& p = world.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x_m[i].allFinite())
      bottom_m = std::min(bottom_m, p.x_m[i].z() - p.radius_m[i]);
  for (DrawnWall& d : drawn)
    d.outer_m = std::min(d.outer_m, domain_m);
  if (std::isfinite(domain_m) && top_m > bottom_m)
    drawn.push_back({ DrawnWall::Kind::DomainWall, domain_m, domain_m, bottom_m, top_m });
  return drawn;
}

/// A box of the section's geometry: [u0, u1] along the plane, [z0, z1] high, the slab's width
/// across.
Marker sectionBox(const std_msgs::Header& header, int id, const Section& section, double u0, double u1, double z0,
                  double z1, const std_msgs::ColorRGBA& colour)
{
  Marker m = marker(header, "section_geometry", id, Marker::CUBE);
  const Vec3 centre = 0.5 * (u0 + u1) * section.along() + Vec3(0.0, 0.0, 0.5 * (z0 + z1));
  m.pose.position = point(centre);
  m.pose.orientation = yawQuaternion(section.yawRad());
  m.scale.x = u1 - u0;
  m.scale.y = section.width_m;
  m.scale.z = z1 - z0;
  m.color = colour;
  return m;
}

/// A ring (a slab with a hole) about the z axis as a TRIANGLE_LIST: its top, bottom, inner and
/// outer faces in `segments` sectors.
Marker ringMesh(const std_msgs::Header& header, int id, double inner_m, double outer_m, double z0, double z1,
                int segments)
{
  Marker m = marker(header, "geometry", id, Marker::TRIANGLE_LIST);
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = kIceColour;
  const auto at = [](double r, double a, double z) { return point(Vec3(r * std::cos(a), r * std::sin(a), z)); };
  const auto quad = [&](const geometry_msgs::Point& a, const geometry_msgs::Point& b, const geometry_msgs::Point& c,
                        const geometry_msgs::Point& d) {
    for (const geometry_msgs::Point* v : { &a, &b, &c, &a, &c, &d })
      m.points.push_back(*v);
  };
  for (int k = 0; k < segments; ++k)
  {
    const double a0 = 2.0 * kPi * k / segments, a1 = 2.0 * kPi * (k + 1) / segments;
    quad(at(inner_m, a0, z1), at(outer_m, a0, z1), at(outer_m, a1, z1), at(inner_m, a1, z1));  // top
    quad(at(inner_m, a0, z0), at(inner_m, a1, z0), at(outer_m, a1, z0), at(outer_m, a0, z0));  // bottom
    quad(at(inner_m, a0, z0), at(inner_m, a0, z1), at(inner_m, a1, z1), at(inner_m, a1, z0));  // the hole
    quad(at(outer_m, a0, z0), at(outer_m, a1, z0), at(outer_m, a1, z1), at(outer_m, a0, z1));  // outside
  }
  return m;
}

/// A vertical cylinder about the z axis as lines: circles at z0 and z1 and `verticals` lines.
Marker cylinderOutline(const std_msgs::Header& header, int id, double radius_m, double z0, double z1, int segments,
                       int verticals)
{
  Marker m = marker(header, "geometry", id, Marker::LINE_LIST);
  m.scale.x = 0.02;
  m.color = kWallColour;
  const auto at = [&](double a, double z) { return point(Vec3(radius_m * std::cos(a), radius_m * std::sin(a), z)); };
  for (int k = 0; k < segments; ++k)
    for (double z : { z0, z1 })
    {
      m.points.push_back(at(2.0 * kPi * k / segments, z));
      m.points.push_back(at(2.0 * kPi * (k + 1) / segments, z));
    }
  for (int k = 0; k < verticals; ++k)
  {
    m.points.push_back(at(2.0 * kPi * k / verticals, z0));
    m.points.push_back(at(2.0 * kPi * k / verticals, z1));
  }
  return m;
}
}  // namespace

visualization_msgs::MarkerArray worldMarkers(const World& world, const std::vector<BondPlace>& broken,
                                             const ros::Time& stamp, const std::string& frame, int radius_bins)
{
  visualization_msgs::MarkerArray out;
  const std_msgs::Header header = headerOf(stamp, frame);
  const auto everywhere = [](const Vec3&) { return true; };
  addBlocks(out, world.particles(), everywhere, header, "particles", kBlockColour, radius_bins);
  addBonds(out, world, broken, everywhere, header, "bonds");
  // The layer as the ring it is, the indenter as a disk in its hole, the domain wall as an outline.
  int id = 0;
  for (const DrawnWall& w : drawnWalls(world))
    if (w.kind == DrawnWall::Kind::DomainWall)
      out.markers.push_back(cylinderOutline(header, id++, w.outer_m, w.bottom_m, w.top_m, 48, 8));
    else if (w.kind == DrawnWall::Kind::Ring)
      out.markers.push_back(ringMesh(header, id++, w.inner_m, w.outer_m, w.bottom_m, w.top_m, 24));
    else
    {
      Marker m = marker(header, "geometry", id++, Marker::CYLINDER);
      m.pose.position = point(Vec3(w.x_m, w.y_m, 0.5 * (w.bottom_m + w.top_m)));
      m.scale.x = m.scale.y = 2.0 * w.outer_m;
      m.scale.z = w.top_m - w.bottom_m;
      m.color = kIndenterColour;
      out.markers.push_back(m);
    }
  return out;
}

visualization_msgs::MarkerArray sectionMarkers(const World& world, const std::vector<BondPlace>& broken,
                                               const Section& section, const ros::Time& stamp,
                                               const std::string& frame, int radius_bins)
{
  visualization_msgs::MarkerArray out;
  const std_msgs::Header header = headerOf(stamp, frame);
  const auto in_slab = [&](const Vec3& p) { return section.contains(p); };
  addBlocks(out, world.particles(), in_slab, header, "section_blocks", kSectionBlockColour, radius_bins);
  addBonds(out, world, broken, in_slab, header, "section_bonds");
  // The geometry's cut: the layer either side of its hole, the indenter in it, the domain wall.
  int id = 0;
  for (const DrawnWall& w : drawnWalls(world))
  {
    // [r0, r1] from the axis on both sides of it
    const auto both_sides = [&](double r0, double r1, const std_msgs::ColorRGBA& colour) {
      out.markers.push_back(sectionBox(header, id++, section, -r1, -r0, w.bottom_m, w.top_m, colour));
      out.markers.push_back(sectionBox(header, id++, section, r0, r1, w.bottom_m, w.top_m, colour));
    };
    if (w.kind == DrawnWall::Kind::Disk)
    {
      const double u = Vec3(w.x_m, w.y_m, 0.0).dot(section.along());  // the axis along the plane (0: the indenter)
      out.markers.push_back(
          sectionBox(header, id++, section, u - w.outer_m, u + w.outer_m, w.bottom_m, w.top_m, kIndenterColour));
    }
    else if (w.kind == DrawnWall::Kind::Ring)
      both_sides(w.inner_m, w.outer_m, kIceColour);
    else
      both_sides(w.outer_m - 0.025, w.outer_m + 0.025, kWallColour);  // the wall, 5 cm thick
  }
  return out;
}

}  // namespace ice_ridge_dem::node
