#pragma once

#include <vector>

#include <Eigen/Core>

#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Mass properties of a rigid clump: a union of possibly overlapping spheres (issue 27). Standalone
/// for now: the World and the step do not use clumps yet.
///
/// Method (both functions below): column integration. A regular midpoint grid of
/// columns_per_axis x columns_per_axis vertical columns covers the union's bounding box in x and y.
/// In each column (x, y fixed) the z-intervals inside each sphere are exact,
/// [z_c - h, z_c + h] with h = sqrt(R^2 - (x - x_c)^2 - (y - y_c)^2); they are merged into their
/// union, so that a point inside several spheres counts once, and 1, z and z^2 are integrated
/// along z analytically on each merged interval. x and y are constant in a column, so the volume,
/// the first moments and all second moments (xx, yy, zz, xy, xz, yz) follow from a 2-D midpoint
/// quadrature of those column integrals alone. Overlaps are thus counted once: the results are the
/// integrals over the union, not sums over the members. The only error is the 2-D quadrature's,
/// largest where a column grazes a sphere's rim (the column length has a square-root edge there);
/// the results are deterministic (no sampling) and do not depend on the members' order (each
/// column's intervals are sorted before they are merged).

/// One sphere of a clump: its centre in whatever frame the caller chooses, and its radius.
struct ClumpMember
{
  Vec3 offset_m = Vec3::Zero();
  double radius_m = 0.0;
};

/// Default grid of unionMassProperties: 400 x 400 columns. Measured on a single sphere: relative
/// errors of the volume 8.4e-6 and of the moments of inertia 1.05e-5 about x and y and 2.1e-5
/// about z (the columns' axis), well under 1e-4; on overlapping clumps of two and three spheres
/// 2e-6 .. 1.4e-5 (test_clump_body). The midpoint rule converges irregularly but at least as
/// h^1.5 (the rim's square-root edge): 100, 200, 400, 800, 1600 columns give 1.6e-4, 2.4e-5,
/// 8.4e-6, 1.9e-6, 6.3e-7 on the sphere's volume. Cost: 1.0 ms (one member) to 1.4 ms (eight),
/// once per clump shape at set-up.
constexpr int kUnionMassColumnsPerAxis = 400;
/// Default grid of submergedUnion: 32 x 32 columns over the submerged part's footprint, 5.5 us
/// (one member) to 8.5 us (eight) per call. Measured on one sphere of radius R cut at depths
/// h = 0.005R ... 2R against pi h^2 (3R - h) / 3: relative volume error 2.6e-4 .. 4e-4 for caps
/// up to h = 0.6R, 1.9e-3 at h = R and for the whole sphere, at most 3.4e-3 (near h = 1.2R), the
/// error always an excess; the centre of buoyancy within 1.1e-3 R of the closed form. On a tilted
/// clump of four spheres against a 4000 x 4000 grid: at most 1.7e-3 (mean 1.2e-3) of the
/// volume, the centre within 0.9 mm for radii of 0.2-0.3 m. (64 x 64: 4.5e-4 and 6.3e-4.)
constexpr int kSubmergedColumnsPerAxis = 32;
/// Largest columns_per_axis either function accepts (10^8 columns, about a second a call).
constexpr int kMaxColumnsPerAxis = 10000;

/// Mass properties of the union of the members at a uniform density.
struct UnionMassProperties
{
  double volume_m3 = 0.0;
  double mass_kg = 0.0;
  Vec3 centre_of_mass_m = Vec3::Zero();  ///< in the members' frame
  /// Inertia tensor about the centre of mass, axes of the members' frame, kg m^2:
  /// I = integral of rho (|r|^2 1 - r r^T) dV with r measured from the centre of mass.
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();
  /// Principal moments I_1 <= I_2 <= I_3, kg m^2 (the eigenvalues of inertia_kgm2, ascending).
  Eigen::Vector3d principal_moments_kgm2 = Eigen::Vector3d::Zero();
  /// Proper rotation (det +1) from the principal frame to the members' frame: its column k is
  /// principal axis k + 1 in the members' frame, and
  /// inertia_kgm2 = principal_to_members * diag(principal_moments_kgm2) * principal_to_members^T.
  /// (For equal moments the axes within their eigenspace are whatever the eigensolver returns.)
  Eigen::Matrix3d principal_to_members = Eigen::Matrix3d::Identity();
};

/// Volume, mass, centre of mass, inertia about the centre of mass and principal frame of the union
/// of `members` (see the method above). members non-empty, every offset_m finite, every radius_m
/// finite and > 0; density_kgpm3 finite and > 0; columns_per_axis in [1, kMaxColumnsPerAxis].
/// Throws std::invalid_argument otherwise, and if so coarse a grid misses the union altogether
/// (possible only with a few columns).
UnionMassProperties unionMassProperties(const std::vector<ClumpMember>& members, double density_kgpm3,
                                        int columns_per_axis = kUnionMassColumnsPerAxis);

/// The part of a union of spheres below a horizontal water surface.
struct SubmergedUnion
{
  double volume_m3 = 0.0;  ///< volume of the union below z = water_level_z_m
  /// Centroid of that volume (the centre of buoyancy), world frame. When nothing is submerged
  /// (volume_m3 = 0) it is the centre of the members' footprint at the water level, a finite point
  /// (so that a lever arm times a zero force stays zero).
  Vec3 centre_of_buoyancy_m = Vec3::Zero();
};

/// Volume and centroid of the union of `members` (centres in the world frame, z up) below
/// z = water_level_z_m: the column method above with each interval clipped at the water level,
/// on a grid over the footprint of the members' submerged parts only. members non-empty, offsets
/// and radii as for unionMassProperties, water_level_z_m finite, columns_per_axis in
/// [1, kMaxColumnsPerAxis]. Throws std::invalid_argument otherwise. A caller that knows the
/// clump is wholly under water should use the union's volume and centre of mass instead (exact
/// to the set-up grid and free).
SubmergedUnion submergedUnion(const std::vector<ClumpMember>& members, double water_level_z_m,
                              int columns_per_axis = kSubmergedColumnsPerAxis);
}  // namespace ice_ridge_dem
