#include "ice_ridge_dem/engine/slab_blocks.h"

#include <random>

#include "ice_ridge_dem/engine/packing.h"

namespace ice_ridge_dem
{
std::vector<ClumpMemberSpec> slabMembers(const SlabShape& shape, double thickness_m, double length_m,
                                         double width_m, int first_id)
{
  const double radius = 0.5 * thickness_m;
  const auto spread = [](int n, double span_m, int k) {
    return n > 1 ? -0.5 * span_m + span_m * static_cast<double>(k) / static_cast<double>(n - 1) : 0.0;
  };
  std::vector<ClumpMemberSpec> members;
  for (int a = 0; a < shape.members_along_length; ++a)
    for (int b = 0; b < shape.members_along_width; ++b)
      members.push_back(ClumpMemberSpec{ first_id++,
                                         Vec3(spread(shape.members_along_length, length_m - thickness_m, a),
                                              spread(shape.members_along_width, width_m - thickness_m, b), 0.0),
                                         radius });
  return members;
}

ClumpSpec drawSlab(const SlabShape& shape, std::uint64_t bits_t, std::uint64_t bits_l, std::uint64_t bits_w, int id)
{
  const double t = uniformFromBits(bits_t, shape.thickness_min_m, shape.thickness_max_m);
  const double length = t * uniformFromBits(bits_l, shape.length_ratio_min, shape.length_ratio_max);
  const double width = t * uniformFromBits(bits_w, shape.width_ratio_min, shape.width_ratio_max);
  ClumpSpec slab;
  slab.id = id;
  slab.members = slabMembers(shape, t, length, width, id * shape.membersPerSlab());
  return slab;
}

namespace
{
constexpr int kVolumeColumns = 120;

double unionVolumeM3(const std::vector<ClumpMemberSpec>& spec_members)
{
  ClumpSpec slab;
  slab.members = spec_members;
  return unionMassProperties(clumpMembersOf(slab), 1.0, kVolumeColumns).volume_m3;
}
}  // namespace

double meanSlabVolumeM3(const SlabShape& shape)
{
  std::mt19937_64 rng(0x51ab);
  const int samples = 64;
  double sum = 0.0;
  for (int k = 0; k < samples; ++k)
  {
    const std::uint64_t a = rng(), b = rng(), c = rng();
    sum += unionVolumeM3(drawSlab(shape, a, b, c, 0).members);
  }
  return sum / samples;
}

double smallestSlabVolumeM3(const SlabShape& shape)
{
  const double t = shape.thickness_min_m;
  return unionVolumeM3(slabMembers(shape, t, shape.length_ratio_min * t, shape.width_ratio_min * t, 0));
}

double largestSlabVolumeM3(const SlabShape& shape)
{
  const double t = shape.thickness_max_m;
  return unionVolumeM3(slabMembers(shape, t, shape.length_ratio_max * t, shape.width_ratio_max * t, 0));
}
}  // namespace ice_ridge_dem
