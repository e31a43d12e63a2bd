#include "ice_ridge_dem/engine/clumps.h"

namespace ice_ridge_dem
{
std::vector<ClumpMember> clumpMembersOf(const ClumpSpec& spec)
{
  std::vector<ClumpMember> members;
  members.reserve(spec.members.size());
  for (const ClumpMemberSpec& m : spec.members)
    members.push_back(ClumpMember{ m.offset_m, m.radius_m });
  return members;
}

UnionMassProperties clumpMassProperties(const ClumpSpec& spec, double density_kgpm3)
{
  return unionMassProperties(clumpMembersOf(spec), density_kgpm3);
}

std::vector<Vec3> clumpMemberCentresM(const ClumpSpec& spec)
{
  const Vec3 centre_of_mass = spec.mass ? spec.mass->centre_of_mass_m : clumpMassProperties(spec, 1.0).centre_of_mass_m;
  const Eigen::Matrix3d rotation = spec.orientation.normalized().toRotationMatrix();
  std::vector<Vec3> centres;
  centres.reserve(spec.members.size());
  for (const ClumpMemberSpec& m : spec.members)
    centres.push_back(spec.position_m + rotation * (m.offset_m - centre_of_mass));
  return centres;
}
}  // namespace ice_ridge_dem
