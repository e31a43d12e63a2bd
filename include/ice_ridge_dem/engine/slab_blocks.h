#pragma once

#include <cstdint>
#include <vector>

#include "ice_ridge_dem/engine/clumps.h"

namespace ice_ridge_dem
{
/// Slab-shaped ice blocks (issue 27, docs/clumps.md): rubble broken from level ice is about as
/// thick as the ice and two to five times as long. A slab of thickness t, length L and width W is
/// a rigid clump of one layer of members_along_length x members_along_width spheres of radius t/2,
/// their centres spread evenly over (L - t) x (W - t), so that its extents are L, W and t; each
/// slab's t, L / t and W / t are drawn uniformly from the ranges.
struct SlabShape
{
  double thickness_min_m = 0.32;
  double thickness_max_m = 0.5;
  double length_ratio_min = 2.0;  ///< length over thickness
  double length_ratio_max = 3.0;
  double width_ratio_min = 1.25;  ///< width over thickness, at most the length's
  double width_ratio_max = 2.0;
  int members_along_length = 3;
  int members_along_width = 2;

  int membersPerSlab() const { return members_along_length * members_along_width; }
  double largestLengthM() const { return length_ratio_max * thickness_max_m; }
  double largestWidthM() const { return width_ratio_max * thickness_max_m; }
};

/// The members of a slab of thickness t, length L (along the input frame's x) and width W
/// (along y), centred on the origin (its centre of mass, by symmetry), ids from first_id.
std::vector<ClumpMemberSpec> slabMembers(const SlabShape& shape, double thickness_m, double length_m,
                                         double width_m, int first_id);

/// One slab drawn from three 64-bit random numbers (thickness, length ratio, width ratio) with
/// clump id `id` and member ids id * membersPerSlab() onwards; at the origin, unrotated.
ClumpSpec drawSlab(const SlabShape& shape, std::uint64_t bits_t, std::uint64_t bits_l, std::uint64_t bits_w, int id);

/// The mean union volume of the shape's slabs, m^3: the mean over a fixed sample of 64 slabs
/// (its own generator, not a run's seed), each integrated on a coarse grid (unionMassProperties,
/// 120 columns: 1e-4). For the block count of a keel and the check of its size.
double meanSlabVolumeM3(const SlabShape& shape);

/// The union volume of the smallest and the largest slab of the shape, m^3.
double smallestSlabVolumeM3(const SlabShape& shape);
double largestSlabVolumeM3(const SlabShape& shape);
}  // namespace ice_ridge_dem
