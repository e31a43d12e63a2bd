#include "section.h"

#include <cmath>
#include <limits>

#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/walls.h"

namespace ice_ridge_dem::node
{
const char* sectionPlaneName(SectionPlane plane)
{
  return plane == SectionPlane::XZ ? "xz" : "yz";
}

std::optional<SectionPlane> sectionPlaneNamed(const std::string& name)
{
  if (name == "xz")
    return SectionPlane::XZ;
  if (name == "yz")
    return SectionPlane::YZ;
  return std::nullopt;
}

Vec3 Section::along() const
{
  return plane == SectionPlane::XZ ? Vec3::UnitX() : Vec3::UnitY();
}

Vec3 Section::normal() const
{
  return Vec3::UnitZ().cross(along());
}

double Section::yawRad() const
{
  return plane == SectionPlane::XZ ? 0.0 : 0.5 * kPi;
}

bool Section::contains(const Vec3& p) const
{
  return std::abs(p.dot(normal())) <= 0.5 * width_m;
}

void appendBreakPlaces(const World& world, std::vector<BondPlace>& places)
{
  const std::vector<BrokenBond>& broken = world.brokenBonds();
  if (places.size() > broken.size())
    places.clear();
  if (places.size() == broken.size())
    return;
  const ParticleStore& p = world.particles();
  std::vector<int> index_of_id;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (static_cast<std::size_t>(p.id[i]) >= index_of_id.size())
      index_of_id.resize(p.id[i] + 1, -1);
    index_of_id[p.id[i]] = static_cast<int>(i);
  }
  const auto centre = [&](int id) -> std::optional<Vec3> {
    if (id < 0 || static_cast<std::size_t>(id) >= index_of_id.size() || index_of_id[id] < 0)
      return std::nullopt;
    return p.x_m[index_of_id[id]];
  };
  const Vec3 nowhere = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = places.size(); k < broken.size(); ++k)
  {
    const BrokenBond& b = broken[k];
    BondPlace place{ nowhere, nowhere };
    if (const auto a = centre(b.id_a))
    {
      place.a_m = *a;
      if (b.wall >= 0 && static_cast<std::size_t>(b.wall) < world.walls().size())
      {
        const WallProximity near = wallProximity(world.walls()[b.wall], world.wallOffsetM(b.wall), *a);
        place.b_m = *a - near.distance_m * near.normal;
      }
      else if (const auto other = centre(b.id_b))
        place.b_m = *other;
    }
    places.push_back(place);
  }
}
}  // namespace ice_ridge_dem::node
