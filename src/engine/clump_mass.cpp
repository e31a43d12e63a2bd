#include "ice_ridge_dem/engine/clump_mass.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

namespace ice_ridge_dem
{
namespace
{
void validateMembers(const char* caller, const std::vector<ClumpMember>& members, int columns_per_axis)
{
  const std::string who(caller);
  if (members.empty())
    throw std::invalid_argument(who + ": members must hold at least one sphere");
  for (std::size_t i = 0; i < members.size(); ++i)
  {
    if (!members[i].offset_m.allFinite())
      throw std::invalid_argument(who + ": members[" + std::to_string(i) + "].offset_m must be finite");
    if (!std::isfinite(members[i].radius_m) || members[i].radius_m <= 0.0)
      throw std::invalid_argument(who + ": members[" + std::to_string(i) + "].radius_m must be finite and > 0");
  }
  if (columns_per_axis < 1 || columns_per_axis > kMaxColumnsPerAxis)
    throw std::invalid_argument(who + ": columns_per_axis must be in [1, " + std::to_string(kMaxColumnsPerAxis) + "]");
}

/// A sphere as the column integration sees it: centre relative to the integration's origin, the
/// squared radius, and the radius of its footprint in x, y (the whole disk, or a submerged cap's).
struct ColumnSphere
{
  double x, y, z, radius_sq, footprint_radius;
};

/// Integrals of 1, x, y, z and the products of two of them over the union (below `top_z` if it
/// is finite), coordinates relative to the origin the spheres were shifted by. The cell area is
/// applied at the end.
struct ColumnSums
{
  double v = 0, x = 0, y = 0, z = 0, xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

/// Adds the integrals of 1, z and z^2 along the column at (x, y) through the union of the
/// `candidates` (below top_z) to l0, l1 and l2. `intervals` is scratch.
void addColumn(const std::vector<ColumnSphere>& spheres, const std::vector<std::size_t>& candidates, double x,
               double y, double top_z, std::vector<std::pair<double, double>>& intervals, double& l0, double& l1,
               double& l2)
{
  intervals.clear();
  for (const std::size_t s : candidates)
  {
    const ColumnSphere& sphere = spheres[s];
    const double dx = x - sphere.x, dy = y - sphere.y;
    const double h_sq = sphere.radius_sq - dx * dx - dy * dy;
    if (h_sq <= 0.0)
      continue;
    const double h = std::sqrt(h_sq);
    const double lo = sphere.z - h, hi = std::min(sphere.z + h, top_z);
    if (lo < hi)
      intervals.emplace_back(lo, hi);
  }
  if (intervals.empty())
    return;
  if (intervals.size() > 1)
    std::sort(intervals.begin(), intervals.end());
  double sum0 = 0, sum1 = 0, sum2 = 0;
  double lo = intervals[0].first, hi = intervals[0].second;
  for (std::size_t k = 1; k <= intervals.size(); ++k)
  {
    if (k < intervals.size() && intervals[k].first <= hi)
    {
      hi = std::max(hi, intervals[k].second);
      continue;
    }
    // [lo, hi] is a merged interval: its integrals of 1, z, z^2.
    sum0 += hi - lo;
    sum1 += 0.5 * (hi * hi - lo * lo);
    sum2 += (hi * hi * hi - lo * lo * lo) / 3.0;
    if (k < intervals.size())
    {
      lo = intervals[k].first;
      hi = intervals[k].second;
    }
  }
  l0 += sum0;
  l1 += sum1;
  l2 += sum2;
}

/// The column method of clump_mass.h on the midpoint grid of n x n columns over
/// [x_lo, x_hi] x [y_lo, y_hi]; with `second_moments` false only v, x, y and z are formed.
/// (Sub-dividing the cells that a rim crosses was tried and is worse: at a whole sphere's rim the
/// column length has a square-root edge, and the plain midpoint's errors in the rim cells offset
/// much of its bias of one sign in the cells just inside; resolving the rim cells alone leaves
/// that bias, 3.6e-5 of a sphere's volume at 400 x 400 instead of 8.4e-6.)
ColumnSums integrateColumns(const std::vector<ColumnSphere>& spheres, double x_lo, double x_hi, double y_lo,
                            double y_hi, int n, double top_z, bool second_moments)
{
  ColumnSums sums;
  const double dx = (x_hi - x_lo) / n, dy = (y_hi - y_lo) / n;
  std::vector<std::size_t> row_candidates;
  std::vector<std::pair<double, double>> intervals;
  row_candidates.reserve(spheres.size());
  intervals.reserve(spheres.size());
  for (int j = 0; j < n; ++j)
  {
    const double y = y_lo + (j + 0.5) * dy;
    // The spheres whose footprint this row of columns crosses.
    row_candidates.clear();
    for (std::size_t s = 0; s < spheres.size(); ++s)
      if (std::abs(y - spheres[s].y) < spheres[s].footprint_radius)
        row_candidates.push_back(s);
    if (row_candidates.empty())
      continue;
    // Along the row, with L_k the column's integral of z^k dz: the sums of L0, x L0, x^2 L0,
    // L1, x L1 and L2 (y is the row's).
    double r_l0 = 0, r_xl0 = 0, r_xxl0 = 0, r_l1 = 0, r_xl1 = 0, r_l2 = 0;
    for (int i = 0; i < n; ++i)
    {
      const double x = x_lo + (i + 0.5) * dx;
      double l0 = 0, l1 = 0, l2 = 0;
      addColumn(spheres, row_candidates, x, y, top_z, intervals, l0, l1, l2);
      r_l0 += l0;
      r_xl0 += x * l0;
      r_l1 += l1;
      if (second_moments)
      {
        r_xxl0 += x * x * l0;
        r_xl1 += x * l1;
        r_l2 += l2;
      }
    }
    sums.v += r_l0;
    sums.x += r_xl0;
    sums.y += y * r_l0;
    sums.z += r_l1;
    if (second_moments)
    {
      sums.xx += r_xxl0;
      sums.yy += y * y * r_l0;
      sums.zz += r_l2;
      sums.xy += y * r_xl0;
      sums.xz += r_xl1;
      sums.yz += y * r_l1;
    }
  }
  const double cell = dx * dy;
  for (double* value : { &sums.v, &sums.x, &sums.y, &sums.z, &sums.xx, &sums.yy, &sums.zz, &sums.xy, &sums.xz,
                         &sums.yz })
    *value *= cell;
  return sums;
}
}  // namespace

UnionMassProperties unionMassProperties(const std::vector<ClumpMember>& members, double density_kgpm3,
                                        int columns_per_axis)
{
  validateMembers("unionMassProperties", members, columns_per_axis);
  if (!std::isfinite(density_kgpm3) || density_kgpm3 <= 0.0)
    throw std::invalid_argument("unionMassProperties: density_kgpm3 must be finite and > 0");

  Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 upper = -lower;
  for (const ClumpMember& member : members)
  {
    lower = lower.cwiseMin(member.offset_m - Vec3::Constant(member.radius_m));
    upper = upper.cwiseMax(member.offset_m + Vec3::Constant(member.radius_m));
  }
  // Integrate about the bounding box's centre: the central second moments below are then
  // differences of numbers of the clump's own size, not of its distance from the frame's origin.
  const Vec3 origin = 0.5 * (lower + upper);
  std::vector<ColumnSphere> spheres;
  spheres.reserve(members.size());
  for (const ClumpMember& member : members)
  {
    const Vec3 c = member.offset_m - origin;
    spheres.push_back({ c.x(), c.y(), c.z(), member.radius_m * member.radius_m, member.radius_m });
  }
  const Vec3 half = 0.5 * (upper - lower);
  const ColumnSums s = integrateColumns(spheres, -half.x(), half.x(), -half.y(), half.y(), columns_per_axis,
                                        std::numeric_limits<double>::infinity(), true);

  if (!(s.v > 0.0))  // only when a few columns miss every sphere
    throw std::invalid_argument("unionMassProperties: columns_per_axis is too small: no column meets the union");
  UnionMassProperties props;
  props.volume_m3 = s.v;
  props.mass_kg = density_kgpm3 * s.v;
  const Vec3 mean(s.x / s.v, s.y / s.v, s.z / s.v);
  props.centre_of_mass_m = origin + mean;
  // Central second moments M_ab = rho integral of r_a r_b dV about the centre of mass.
  Eigen::Matrix3d second;
  second(0, 0) = s.xx - s.x * mean.x();
  second(1, 1) = s.yy - s.y * mean.y();
  second(2, 2) = s.zz - s.z * mean.z();
  second(0, 1) = second(1, 0) = s.xy - s.x * mean.y();
  second(0, 2) = second(2, 0) = s.xz - s.x * mean.z();
  second(1, 2) = second(2, 1) = s.yz - s.y * mean.z();
  second *= density_kgpm3;
  props.inertia_kgm2 = second.trace() * Eigen::Matrix3d::Identity() - second;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(props.inertia_kgm2);
  props.principal_moments_kgm2 = solver.eigenvalues();  // ascending
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0.0)
    axes.col(2) = -axes.col(2);
  props.principal_to_members = axes;
  return props;
}

SubmergedUnion submergedUnion(const std::vector<ClumpMember>& members, double water_level_z_m, int columns_per_axis)
{
  validateMembers("submergedUnion", members, columns_per_axis);
  if (!std::isfinite(water_level_z_m))
    throw std::invalid_argument("submergedUnion: water_level_z_m must be finite");

  // The grid covers only the footprint of the submerged parts: a member wholly under water
  // contributes its disk, one cut by the surface the disk of its cap, a dry one nothing.
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  double all_x_lo = x_lo, all_x_hi = -x_lo, all_y_lo = x_lo, all_y_hi = -x_lo;
  std::vector<ColumnSphere> spheres;
  spheres.reserve(members.size());
  for (const ClumpMember& member : members)
  {
    const Vec3& c = member.offset_m;
    const double r = member.radius_m;
    all_x_lo = std::min(all_x_lo, c.x() - r);
    all_x_hi = std::max(all_x_hi, c.x() + r);
    all_y_lo = std::min(all_y_lo, c.y() - r);
    all_y_hi = std::max(all_y_hi, c.y() + r);
    const double above = c.z() - water_level_z_m;  // height of the centre above the water
    if (above >= r)
      continue;
    const double footprint = above <= 0.0 ? r : std::sqrt(r * r - above * above);
    x_lo = std::min(x_lo, c.x() - footprint);
    x_hi = std::max(x_hi, c.x() + footprint);
    y_lo = std::min(y_lo, c.y() - footprint);
    y_hi = std::max(y_hi, c.y() + footprint);
    spheres.push_back({ c.x(), c.y(), c.z() - water_level_z_m, r * r, footprint });
  }
  SubmergedUnion result;
  if (spheres.empty())
  {
    result.centre_of_buoyancy_m = Vec3(0.5 * (all_x_lo + all_x_hi), 0.5 * (all_y_lo + all_y_hi), water_level_z_m);
    return result;
  }
  // Integrate about the footprint's centre at the water level.
  const double x0 = 0.5 * (x_lo + x_hi), y0 = 0.5 * (y_lo + y_hi);
  for (ColumnSphere& sphere : spheres)
  {
    sphere.x -= x0;
    sphere.y -= y0;
  }
  const ColumnSums s = integrateColumns(spheres, x_lo - x0, x_hi - x0, y_lo - y0, y_hi - y0, columns_per_axis,
                                        0.0, false);
  result.volume_m3 = s.v;
  if (s.v > 0.0)
    result.centre_of_buoyancy_m = Vec3(x0 + s.x / s.v, y0 + s.y / s.v, water_level_z_m + s.z / s.v);
  else  // a sliver thinner than the grid's cells: no column hit it
    result.centre_of_buoyancy_m = Vec3(x0, y0, water_level_z_m);
  return result;
}
}  // namespace ice_ridge_dem
