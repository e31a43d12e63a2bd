#include "conversions.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ice_ridge_dem/config/material_config.h"

namespace ice_ridge_dem::node
{
namespace
{
std::optional<std::string> outside(const char* name, double value, const Range& range)
{
  if (range.contains(value))
    return std::nullopt;
  std::ostringstream s;
  s << name << ": " << value << " is outside the allowed range " << range.describe();
  if (std::isnan(value))
    s.str(std::string(name) + ": NaN is not allowed (allowed range " + range.describe() + ")");
  return s.str();
}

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

std::optional<std::string> checkBondParams(const BondParams& p)
{
  const BondRanges r = BondRanges::paper();
  if (auto e = outside("normal_stiffness_npm3", p.normal_stiffness_npm3, r.normal_stiffness_npm3))
    return e;
  if (auto e = outside("shear_factor", p.shear_factor, Range::closed(0.0, 5.0)))
    return e;
  if (auto e = outside("strength_pa", p.strength_pa, r.strength_pa))
    return e;
  if (auto e = outside("disk_scale", p.disk_scale, r.disk_scale))
    return e;
  return outside("dissipation_distance_m", p.dissipation_distance_m, r.dissipation_distance_m);
}

visualization_msgs::MarkerArray worldMarkers(const World& world, const ros::Time& stamp, const std::string& frame,
                                             int radius_bins)
{
  visualization_msgs::MarkerArray out;
  const ParticleStore& p = world.particles();
  double r_min = 1e9, r_max = 0.0;
  for (double r : p.radius_m)
  {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  const double width = radius_bins > 0 && r_max > r_min ? (r_max - r_min) / radius_bins : 1.0;
  for (int bin = 0; bin < radius_bins; ++bin)
  {
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = frame;
    m.ns = "particles";
    m.id = bin;
    m.type = visualization_msgs::Marker::SPHERE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    const double diameter = 2.0 * (r_min + (bin + 0.5) * width);
    m.scale.x = m.scale.y = m.scale.z = diameter;
    m.color = color(0.75f, 0.88f, 1.0f, 0.9f);
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      const int b = std::min(radius_bins - 1, static_cast<int>((p.radius_m[i] - r_min) / width));
      if (b == bin && p.x_m[i].allFinite())
        m.points.push_back(point(p.x_m[i]));
    }
    out.markers.push_back(m);
  }

  visualization_msgs::Marker bonds;
  bonds.header.stamp = stamp;
  bonds.header.frame_id = frame;
  bonds.ns = "bonds";
  bonds.id = 0;
  bonds.type = visualization_msgs::Marker::LINE_LIST;
  bonds.action = visualization_msgs::Marker::ADD;
  bonds.pose.orientation.w = 1.0;
  bonds.scale.x = 0.03;
  const auto add_line = [&](const Vec3& a, const Vec3& b, const std_msgs::ColorRGBA& c) {
    bonds.points.push_back(point(a));
    bonds.points.push_back(point(b));
    bonds.colors.push_back(c);
    bonds.colors.push_back(c);
  };
  const BondTable& pairs = world.pairBonds();
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    const bool softening = pairs.state[k] == BondStatus::Softening;
    add_line(p.x_m[pairs.i[k]], p.x_m[pairs.j[k]], softening ? color(1.0f, 0.85f, 0.0f) : color(0.1f, 0.8f, 0.2f));
  }
  // Broken bonds: a short red tick at the blocks that lost them (the partner may be far by now).
  std::vector<int> index_of_id;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (static_cast<std::size_t>(p.id[i]) >= index_of_id.size())
      index_of_id.resize(p.id[i] + 1, -1);
    index_of_id[p.id[i]] = static_cast<int>(i);
  }
  for (const BrokenBond& b : world.brokenBonds())
  {
    if (b.id_a < 0 || static_cast<std::size_t>(b.id_a) >= index_of_id.size() || index_of_id[b.id_a] < 0)
      continue;
    const Vec3& a = p.x_m[index_of_id[b.id_a]];
    Vec3 towards = Vec3(0.0, 0.0, 0.15);
    if (b.id_b >= 0 && static_cast<std::size_t>(b.id_b) < index_of_id.size() && index_of_id[b.id_b] >= 0)
      towards = 0.5 * (p.x_m[index_of_id[b.id_b]] - a);
    add_line(a, a + towards, color(0.9f, 0.1f, 0.1f));
  }
  out.markers.push_back(bonds);

  int id = 0;
  for (std::size_t w = 0; w < world.walls().size(); ++w)
  {
    const WallSpec& wall = world.walls()[w];
    if (wall.type == WallType::Plane)
      continue;
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = frame;
    m.ns = "geometry";
    m.id = id++;
    m.type = visualization_msgs::Marker::CYLINDER;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    const Vec3 base = wall.point_m + world.wallOffsetM(w);
    if (wall.type == WallType::Cylinder)
    {
      m.pose.position = point(base);
      m.scale.x = m.scale.y = 2.0 * wall.radius_m;
      m.scale.z = 0.02;
      m.color = color(0.5f, 0.5f, 0.5f, 0.3f);
    }
    else
    {
      m.pose.position = point(base + 0.5 * (wall.bottom_m + wall.top_m) * wall.axis);
      m.scale.x = m.scale.y = 2.0 * wall.radius_m;
      m.scale.z = wall.top_m - wall.bottom_m;
      const bool plug = wall.inner_radius_m == 0.0;
      m.color = plug ? color(0.9f, 0.4f, 0.1f, 0.9f) : color(0.85f, 0.9f, 0.95f, 0.35f);
    }
    out.markers.push_back(m);
  }
  return out;
}
}  // namespace ice_ridge_dem::node
