// Rigid clumps of spheres (issue 27), the standalone parts: the mass properties of a union of
// spheres (column integration) and the NO_SQUISH rotation of a rigid body, against closed forms.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/clump_mass.h"
#include "ice_ridge_dem/engine/rigid_rotation.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{
double relativeError(double value, double reference)
{
  return std::abs(value / reference - 1.0);
}

/// Integral of f over [a, b] by 5-point Gauss-Legendre: exact (to rounding) for polynomials of
/// degree <= 9.
double gaussLegendre5(const std::function<double(double)>& f, double a, double b)
{
  static const double nodes[5] = { 0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                   0.9061798459386640 };
  static const double weights[5] = { 0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                     0.2369268850561891, 0.2369268850561891 };
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0.0;
  for (int i = 0; i < 5; ++i)
    sum += weights[i] * f(mid + half * nodes[i]);
  return half * sum;
}

/// A sphere on the symmetry axis of a row of spheres: centre s_m along the axis, radius.
struct AxialSphere
{
  double s_m, radius_m;
};

/// Exact integrals of a union of spheres whose centres lie on one line (a solid of revolution),
/// in the coordinate s along it: the cross-section's squared radius is
/// r^2(s) = max_i (R_i^2 - (s - s_i)^2)^+, a single quadratic between the breakpoints (the ends
/// s_i +- R_i and the planes where two spheres' sections are equal), so Gauss-Legendre on each
/// piece integrates the polynomials below exactly, up to s = s_top.
struct RowIntegrals
{
  double volume = 0, first = 0, second = 0;  // integrals of pi r^2 (1, s, s^2) ds
  double quartic = 0;                        // integral of pi r^4 ds
};
RowIntegrals rowIntegrals(const std::vector<AxialSphere>& row, double s_top = 1e300)
{
  std::vector<double> cuts;
  for (const AxialSphere& a : row)
  {
    cuts.push_back(a.s_m - a.radius_m);
    cuts.push_back(a.s_m + a.radius_m);
    for (const AxialSphere& b : row)
      if (b.s_m != a.s_m)
        cuts.push_back((a.radius_m * a.radius_m - b.radius_m * b.radius_m + b.s_m * b.s_m - a.s_m * a.s_m) /
                       (2.0 * (b.s_m - a.s_m)));
  }
  cuts.push_back(s_top);
  std::sort(cuts.begin(), cuts.end());
  const auto r_sq = [&row](double s) {
    double best = 0.0;
    for (const AxialSphere& a : row)
      best = std::max(best, a.radius_m * a.radius_m - (s - a.s_m) * (s - a.s_m));
    return best;
  };
  RowIntegrals out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
  {
    const double lo = cuts[k], hi = std::min(cuts[k + 1], s_top);
    if (hi <= lo)
      continue;
    // The quadratic that is the section on this piece (the largest one at its middle).
    const double mid = 0.5 * (lo + hi);
    const AxialSphere* top = nullptr;
    for (const AxialSphere& a : row)
      if (top == nullptr || a.radius_m * a.radius_m - (mid - a.s_m) * (mid - a.s_m) >
                                top->radius_m * top->radius_m - (mid - top->s_m) * (mid - top->s_m))
        top = &a;
    if (r_sq(mid) <= 0.0)
      continue;
    const auto piece = [top](double s) { return top->radius_m * top->radius_m - (s - top->s_m) * (s - top->s_m); };
    out.volume += kPi * gaussLegendre5([&](double s) { return piece(s); }, lo, hi);
    out.first += kPi * gaussLegendre5([&](double s) { return piece(s) * s; }, lo, hi);
    out.second += kPi * gaussLegendre5([&](double s) { return piece(s) * s * s; }, lo, hi);
    out.quartic += kPi * gaussLegendre5([&](double s) { return piece(s) * piece(s); }, lo, hi);
  }
  return out;
}

/// The row's members placed along `axis` (unit) from `origin`.
std::vector<ClumpMember> placeRow(const std::vector<AxialSphere>& row, const Vec3& origin, const Vec3& axis)
{
  std::vector<ClumpMember> members;
  for (const AxialSphere& a : row)
    members.push_back({ origin + a.s_m * axis, a.radius_m });
  return members;
}

/// Exact mass properties of a row: volume, centre along the axis, moment about the axis
/// rho integral of pi r^4 / 2 ds and transverse moment about the centre
/// rho integral of pi r^2 (r^2 / 4 + (s - s_c)^2) ds.
struct RowMass
{
  double volume, centre_s, axial, transverse;
};
RowMass rowMass(const std::vector<AxialSphere>& row, double density)
{
  const RowIntegrals i = rowIntegrals(row);
  const double centre = i.first / i.volume;
  const double central_second = i.second - centre * i.first;
  return { i.volume, centre, density * i.quartic / 2.0, density * (i.quartic / 4.0 + central_second) };
}

/// Checks that `call` throws std::invalid_argument whose message names `field`.
void expectInvalid(const std::function<void()>& call, const std::string& field)
{
  try
  {
    call();
    ADD_FAILURE() << "no exception; expected one naming " << field;
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what() << " does not name " << field;
  }
}

// ------------------------------------------------------------------------------------------------
// Mass properties of a union of spheres.

TEST(ClumpMass, SingleSphere)
{
  // Closed form: V = 4/3 pi R^3, I = 2/5 m R^2 about every axis through the centre, centre of
  // mass at the centre. The default 400 x 400 grid: volume within 1e-5, moments within 3e-5
  // (measured 8.4e-6, and 1.05e-5 about x and y, 2.1e-5 about z, the columns' axis), products
  // of inertia 1e-18 of the moment.
  const double r = 0.35, rho = 920.0;
  const Vec3 centre(1.7, -0.4, -2.3);
  const UnionMassProperties p = unionMassProperties({ { centre, r } }, rho);
  const double volume = sphereVolumeM3(r), inertia = 0.4 * rho * volume * r * r;
  EXPECT_LT(relativeError(p.volume_m3, volume), 1e-5);
  EXPECT_LT(relativeError(p.mass_kg, rho * volume), 1e-5);
  EXPECT_LT((p.centre_of_mass_m - centre).norm(), 1e-12);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_LT(relativeError(p.inertia_kgm2(a, a), inertia), 3e-5) << "axis " << a;
    EXPECT_LT(relativeError(p.principal_moments_kgm2[a], inertia), 3e-5) << "principal " << a;
    for (int b = 0; b < 3; ++b)
      if (b != a)
      {
        EXPECT_LT(std::abs(p.inertia_kgm2(a, b)), 1e-12 * inertia) << a << b;
      }
  }
  EXPECT_NEAR(p.principal_to_members.determinant(), 1.0, 1e-12);
}

TEST(ClumpMass, TwoOverlappingSpheresCountTheLensOnce)
{
  // Two equal spheres, centres d = 1.2 R apart along an oblique axis: the union is a solid of
  // revolution. Closed forms, u along the axis from the upper centre:
  //   V = 2 pi integral_{-d/2}^{R} (R^2 - u^2) du = 2 pi (2R^3/3 + R^2 d/2 - d^3/24)
  //     = 2 (4/3 pi R^3) - pi (4R + d)(2R - d)^2 / 12 (two spheres minus the lens),
  //   I_axis = rho integral pi r^4 / 2 dz = rho pi (8R^5/15 + R^4 d/2 - R^2 d^3/12 + d^5/160),
  //   I_transverse = rho integral pi r^2 (r^2/4 + z^2) dz about the centre (Gauss-Legendre, exact).
  // Grid 400 x 400 within 1e-4 (measured: volume 4.1e-6, axial 8.4e-6, transverse 2.2e-6 and
  // 6.9e-6); the plain sum of the two spheres' volumes and moments about the same centre counts
  // the lens twice and is off by 11.6 % (volume), 6.1 % (axial) and 1.9 % (transverse).
  const double r = 0.3, d = 1.2 * r, rho = 910.0;
  const Vec3 axis = Vec3(1.0, 2.0, 2.0) / 3.0, origin(-0.8, 2.1, 0.4);
  const std::vector<AxialSphere> row = { { -0.5 * d, r }, { 0.5 * d, r } };
  const std::vector<ClumpMember> members = placeRow(row, origin, axis);
  const UnionMassProperties p = unionMassProperties(members, rho);

  const double volume = 2.0 * kPi * (2.0 * r * r * r / 3.0 + r * r * d / 2.0 - d * d * d / 24.0);
  const double lens = kPi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;
  ASSERT_NEAR(volume, 2.0 * sphereVolumeM3(r) - lens, 1e-15);
  const double axial = rho * kPi *
                       (8.0 * std::pow(r, 5) / 15.0 + std::pow(r, 4) * d / 2.0 - r * r * d * d * d / 12.0 +
                        std::pow(d, 5) / 160.0);
  const RowMass exact = rowMass(row, rho);
  ASSERT_NEAR(exact.volume / volume, 1.0, 1e-13);  // the reference integrator against the closed form
  ASSERT_NEAR(exact.axial / axial, 1.0, 1e-13);
  ASSERT_NEAR(exact.centre_s, 0.0, 1e-15);

  EXPECT_LT(relativeError(p.volume_m3, volume), 1e-4);
  EXPECT_LT((p.centre_of_mass_m - origin).norm(), 1e-12);
  // The axis is the smallest principal moment; the transverse pair is degenerate.
  EXPECT_LT(relativeError(p.principal_moments_kgm2[0], axial), 1e-4);
  EXPECT_LT(relativeError(p.principal_moments_kgm2[1], exact.transverse), 1e-4);
  EXPECT_LT(relativeError(p.principal_moments_kgm2[2], exact.transverse), 1e-4);
  EXPECT_GT(std::abs(p.principal_to_members.col(0).dot(axis)), 1.0 - 1e-9);
  EXPECT_LT(relativeError(axis.dot(p.inertia_kgm2 * axis), axial), 1e-4);

  // A sum of the members' own moments (parallel axes to the same centre) fails the same test.
  const double member_mass = rho * sphereVolumeM3(r);
  const double summed_axial = 2.0 * 0.4 * member_mass * r * r;
  const double summed_transverse = 2.0 * (0.4 * member_mass * r * r + member_mass * 0.25 * d * d);
  EXPECT_GT(relativeError(2.0 * sphereVolumeM3(r), volume), 1e-2);
  EXPECT_GT(relativeError(summed_axial, axial), 1e-2);
  EXPECT_GT(relativeError(summed_transverse, exact.transverse), 1e-2);
}

TEST(ClumpMass, ThreeInARowConvergesToTheSolidOfRevolution)
{
  // Three overlapping spheres of different radii in a row: the exact solid-of-revolution integrals
  // (rowMass) are the reference. The grid's error falls at least as h^1.5 (the rim's
  // square-root edge): the largest relative error of the volume, the moments and the centre
  // (over the smallest radius) measured 2.1e-4 at 100, 4.3e-5 at 200 and 1.4e-5 at 400 columns
  // per axis (ratios 4.9 and 3.1).
  const double rho = 900.0;
  const std::vector<AxialSphere> row = { { 0.0, 0.3 }, { 0.45, 0.35 }, { 0.85, 0.25 } };
  const Vec3 axis = Vec3(0.6, 0.0, 0.8), origin(3.0, -1.0, -4.0);
  const std::vector<ClumpMember> members = placeRow(row, origin, axis);
  const RowMass exact = rowMass(row, rho);
  double previous = 0.0;
  for (const int n : { 100, 200, 400 })
  {
    const UnionMassProperties p = unionMassProperties(members, rho, n);
    const double error = std::max({ relativeError(p.volume_m3, exact.volume),
                                    relativeError(p.principal_moments_kgm2[0], exact.axial),
                                    relativeError(p.principal_moments_kgm2[1], exact.transverse),
                                    relativeError(p.principal_moments_kgm2[2], exact.transverse),
                                    (p.centre_of_mass_m - (origin + exact.centre_s * axis)).norm() / 0.3 });
    SCOPED_TRACE("columns per axis " + std::to_string(n) + ", largest relative error " + std::to_string(error));
    if (n == 400)
    {
      EXPECT_LT(error, 1e-4);
    }
    if (previous > 0.0)
    {
      EXPECT_LT(error, previous / 2.0);  // 2^1 at least; 2^1.5 = 2.8 expected
    }
    previous = error;
  }
}

TEST(ClumpMass, LShapedClumpAgainstAFinerGridAndItsPrincipalFrame)
{
  // Not a solid of revolution: three spheres in an L. Reference: the same integrals on a 4x finer
  // grid (1600 x 1600, error ~1e-6). The principal frame must diagonalise the tensor, be a proper
  // rotation and order the moments ascending; the members' order must not matter; rotating and moving the clump must rotate the
  // tensor (I' = Q I Q^T) and move the centre, to the grid's error. Measured against the fine
  // grid: as given 5.4e-7 (volume), 1.5e-6 (tensor, relative to I_3); turned 9.0e-6, 2.9e-5.
  const double rho = 920.0;
  const std::vector<ClumpMember> members = { { Vec3(0.0, 0.0, 0.0), 0.3 },
                                             { Vec3(0.45, 0.0, 0.1), 0.28 },
                                             { Vec3(0.0, 0.4, -0.05), 0.25 } };
  const UnionMassProperties p = unionMassProperties(members, rho);
  const UnionMassProperties fine = unionMassProperties(members, rho, 1600);
  const double scale = fine.principal_moments_kgm2[2];
  EXPECT_LT(relativeError(p.volume_m3, fine.volume_m3), 5e-5);
  EXPECT_LT((p.centre_of_mass_m - fine.centre_of_mass_m).norm(), 1e-5);
  EXPECT_LT((p.inertia_kgm2 - fine.inertia_kgm2).norm() / scale, 5e-5);

  const Eigen::Matrix3d& axes = p.principal_to_members;
  EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
  EXPECT_LT((axes.transpose() * axes - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT(p.principal_moments_kgm2[0], p.principal_moments_kgm2[1]);
  EXPECT_LT(p.principal_moments_kgm2[1], p.principal_moments_kgm2[2]);
  const Eigen::Matrix3d rebuilt = axes * p.principal_moments_kgm2.asDiagonal() * axes.transpose();
  EXPECT_LT((rebuilt - p.inertia_kgm2).norm() / scale, 1e-12);

  // The members' order does not matter, to the bit.
  const std::vector<ClumpMember> reordered = { members[2], members[0], members[1] };
  const UnionMassProperties r = unionMassProperties(reordered, rho);
  EXPECT_EQ(r.volume_m3, p.volume_m3);
  EXPECT_EQ(r.centre_of_mass_m, p.centre_of_mass_m);
  EXPECT_EQ(r.inertia_kgm2, p.inertia_kgm2);

  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.9, Vec3(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  std::vector<ClumpMember> turned = members;
  for (ClumpMember& m : turned)
    m.offset_m = q * m.offset_m + Vec3(5.0, 6.0, -7.0);
  const UnionMassProperties t = unionMassProperties(turned, rho);
  EXPECT_LT(relativeError(t.volume_m3, fine.volume_m3), 5e-5);
  EXPECT_LT((t.centre_of_mass_m - (q * fine.centre_of_mass_m + Vec3(5.0, 6.0, -7.0))).norm(), 1e-5);
  EXPECT_LT((t.inertia_kgm2 - q * fine.inertia_kgm2 * q.transpose()).norm() / scale, 5e-5);
  EXPECT_LT((t.principal_moments_kgm2 - fine.principal_moments_kgm2).norm() / scale, 5e-5);
}

TEST(ClumpMass, SubmergedCapOfOneSphere)
{
  // A sphere of radius R cut at depth h (water level minus the sphere's bottom): the cap below the
  // water has V = pi h^2 (3R - h) / 3, and its centroid lies on the vertical through the centre,
  // 3 (2R - h)^2 / (4 (3R - h)) below the centre (h = 2R: the centre; h = R: 3R/8 below it).
  // Default 32 x 32 grid over the cap's footprint: measured relative volume errors 2.7e-4
  // (h = 0.1R), 3.5e-4 (0.5R), 1.9e-3 (R), 2.2e-3 (1.5R), 1.9e-3 (1.9R, 2R), the centroid within
  // 6.3e-4 R (x and y exact by symmetry); checked to 2.5e-3 and 1e-3 R.
  const double r = 0.4, water = 0.1;
  const Vec3 centre_xy(0.3, -0.2, 0.0);
  for (const double fraction : { 0.1, 0.5, 1.0, 1.5, 1.9, 2.0 })
  {
    const double h = fraction * r, centre_z = water - h + r;
    const SubmergedUnion s = submergedUnion({ { Vec3(centre_xy.x(), centre_xy.y(), centre_z), r } }, water);
    const double volume = kPi * h * h * (3.0 * r - h) / 3.0;
    const double centroid_z = centre_z - 3.0 * (2.0 * r - h) * (2.0 * r - h) / (4.0 * (3.0 * r - h));
    SCOPED_TRACE("h / R = " + std::to_string(fraction));
    EXPECT_LT(relativeError(s.volume_m3, volume), 2.5e-3);
    EXPECT_NEAR(s.centre_of_buoyancy_m.x(), centre_xy.x(), 1e-12);
    EXPECT_NEAR(s.centre_of_buoyancy_m.y(), centre_xy.y(), 1e-12);
    EXPECT_NEAR(s.centre_of_buoyancy_m.z(), centroid_z, 1e-3 * r);
  }
  // Dry: nothing below the water, a finite centre at the water level.
  const SubmergedUnion dry = submergedUnion({ { Vec3(0.0, 0.0, water + r + 0.01), r } }, water);
  EXPECT_EQ(dry.volume_m3, 0.0);
  EXPECT_TRUE(dry.centre_of_buoyancy_m.allFinite());
  EXPECT_EQ(dry.centre_of_buoyancy_m.z(), water);
}

TEST(ClumpMass, SubmergedUnionOfAVerticalPair)
{
  // Two overlapping spheres one above the other, cut by the water between them: the submerged
  // union is the solid of revolution below the water, integral of pi r^2(z) dz up to the water
  // (rowIntegrals, exact). Grid 64 x 64: relative volume errors measured 9.3e-6 .. 2.4e-4, the
  // centroid within 5.3e-5 of the lower radius; checked to 5e-4 and 3e-4. Wholly under water,
  // the submerged union is the union: submergedUnion and unionMassProperties agree to rounding
  // (2e-16) on the same grid.
  const std::vector<AxialSphere> row = { { -0.2, 0.3 }, { 0.2, 0.25 } };
  const Vec3 base(0.7, 0.1, -0.3);
  const std::vector<ClumpMember> members = placeRow(row, base, Vec3::UnitZ());
  for (const double water_s : { -0.3, 0.0, 0.1, 0.35 })
  {
    const RowIntegrals below = rowIntegrals(row, water_s);
    const SubmergedUnion s = submergedUnion(members, base.z() + water_s, 64);
    SCOPED_TRACE("water at s = " + std::to_string(water_s));
    EXPECT_LT(relativeError(s.volume_m3, below.volume), 5e-4);
    EXPECT_NEAR(s.centre_of_buoyancy_m.x(), base.x(), 1e-12);
    EXPECT_NEAR(s.centre_of_buoyancy_m.y(), base.y(), 1e-12);
    EXPECT_NEAR(s.centre_of_buoyancy_m.z(), base.z() + below.first / below.volume, 3e-4 * 0.3);
  }
  const SubmergedUnion wet = submergedUnion(members, 5.0, 64);
  const UnionMassProperties whole = unionMassProperties(members, 1.0, 64);
  EXPECT_NEAR(wet.volume_m3 / whole.volume_m3, 1.0, 1e-12);
  EXPECT_LT((wet.centre_of_buoyancy_m - whole.centre_of_mass_m).norm(), 1e-12);
}

TEST(ClumpMass, BadInputNamesTheField)
{
  const std::vector<ClumpMember> good = { { Vec3::Zero(), 0.3 }, { Vec3(0.3, 0.0, 0.0), 0.3 } };
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  expectInvalid([] { unionMassProperties({}, 900.0); }, "members");
  expectInvalid([&] { unionMassProperties({ { Vec3(nan, 0.0, 0.0), 0.3 } }, 900.0); }, "members[0].offset_m");
  for (const double bad_radius : { 0.0, -0.3, nan, inf })
  {
    std::vector<ClumpMember> members = good;
    members[1].radius_m = bad_radius;
    expectInvalid([&] { unionMassProperties(members, 900.0); }, "members[1].radius_m");
    expectInvalid([&] { submergedUnion(members, 0.0); }, "members[1].radius_m");
  }
  for (const double bad_density : { 0.0, -1.0, nan, inf })
    expectInvalid([&] { unionMassProperties(good, bad_density); }, "density_kgpm3");
  for (const int bad_columns : { 0, -4, kMaxColumnsPerAxis + 1 })
  {
    expectInvalid([&] { unionMassProperties(good, 900.0, bad_columns); }, "columns_per_axis");
    expectInvalid([&] { submergedUnion(good, 0.0, bad_columns); }, "columns_per_axis");
  }
  // One column, at the centre of the bounding box of two spheres far apart, meets neither.
  expectInvalid([] { unionMassProperties({ { Vec3(-1.0, 0.0, 0.0), 0.3 }, { Vec3(1.0, 0.0, 0.0), 0.3 } }, 900.0, 1); },
                "columns_per_axis");
  expectInvalid([] { submergedUnion({}, 0.0); }, "members");
  expectInvalid([&] { submergedUnion({ { Vec3(0.0, inf, 0.0), 0.3 } }, 0.0); }, "members[0].offset_m");
  expectInvalid([&] { submergedUnion(good, nan); }, "water_level_z_m");
}

// ------------------------------------------------------------------------------------------------
// NO_SQUISH rotation.

/// A velocity-Verlet rotation step: half kick, free rotation, torque at the new orientation,
/// half kick.
void verletStep(RigidRotationState& s, const Eigen::Vector3d& moments, double dt,
                const std::function<Vec3(const RigidRotationState&)>& torque)
{
  kickTorque(s, torque(s), 0.5 * dt);
  freeRotate(s, moments, dt);
  kickTorque(s, torque(s), 0.5 * dt);
}

struct FreeRun
{
  double angular_momentum_error = 0, energy_error = 0, energy_error_first_half = 0, norm_error = 0;
  int sign_changes = 0;
};
/// A free asymmetric top (I = 1, 2, 3 kg m^2) spun about its intermediate axis at 1 rad/s with a
/// 1 % perturbation, for `steps` steps of dt: the largest relative errors of the world angular
/// momentum and the energy, and the sign changes of the body's omega_2 (the tumbles).
FreeRun runIntermediateAxis(double dt, int steps)
{
  const Eigen::Vector3d moments(1.0, 2.0, 3.0);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Vec3(1.0, 2.0, 3.0).normalized()));
  RigidRotationState s = makeRigidRotationState(q0, q0 * Vec3(0.01, 1.0, 0.01), moments);
  const Vec3 l0 = worldAngularMomentum(s);
  const double e0 = rotationalKineticEnergyJ(s, moments);
  FreeRun run;
  double previous = 1.0;
  for (int n = 0; n < steps; ++n)
  {
    freeRotate(s, moments, dt);
    run.angular_momentum_error = std::max(run.angular_momentum_error, (worldAngularMomentum(s) - l0).norm() / l0.norm());
    run.energy_error = std::max(run.energy_error, relativeError(rotationalKineticEnergyJ(s, moments), e0));
    if (n < steps / 2)
      run.energy_error_first_half = run.energy_error;
    run.norm_error = std::max(run.norm_error, std::abs(s.q_body_to_world.norm() - 1.0));
    const double omega_2 = bodyAngularVelocity(s, moments).y();
    if (omega_2 * previous < 0.0)
      ++run.sign_changes;
    previous = omega_2;
  }
  return run;
}

TEST(RigidRotation, FreeAsymmetricBodyTumblesAndConserves)
{
  // Spin about the intermediate axis is unstable (the Dzhanibekov effect): omega_2 reverses
  // again and again. A free body conserves its world angular momentum exactly (every sub-flow is
  // rotation-invariant): measured 1.4e-13 .. 3.8e-13 over 1e5 steps, checked to 1e-9. The energy error of
  // NO_SQUISH is bounded, O((omega dt)^2): measured 9.0e-6 at omega dt = 0.01 and 2.26e-6 at
  // 0.005 (the ratio 4.0 of a second-order scheme), no larger in the run's second half than in
  // its first (no drift). 1e-6 needs omega dt <= 0.003 (3.6e-7 at 0.002). |q| = 1 to 3e-14.
  // Tumbles (sign changes of omega_2) in the three runs: 51, 26, 10.
  const FreeRun coarse = runIntermediateAxis(0.01, 100000);
  EXPECT_LT(coarse.angular_momentum_error, 1e-9);
  EXPECT_LT(coarse.energy_error, 1.2e-5);
  EXPECT_LE(coarse.energy_error, 1.05 * coarse.energy_error_first_half);
  EXPECT_LT(coarse.norm_error, 1e-12);
  EXPECT_GE(coarse.sign_changes, 20);
  const FreeRun fine = runIntermediateAxis(0.005, 100000);
  EXPECT_LT(fine.angular_momentum_error, 1e-9);
  EXPECT_NEAR(coarse.energy_error / fine.energy_error, 4.0, 0.4);
  EXPECT_GE(fine.sign_changes, 10);
  const FreeRun finest = runIntermediateAxis(0.002, 100000);
  EXPECT_LT(finest.energy_error, 1e-6);
  EXPECT_GE(finest.sign_changes, 4);
}

TEST(RigidRotation, SymmetricTopPrecessesAtTheEulerRate)
{
  // Prolate symmetric body, I_1 = I_2 = 2 > I_3 = 1 kg m^2. Euler's equations in the body frame:
  // d omega_1/dt = -Omega omega_2, d omega_2/dt = Omega omega_1, omega_3 constant, with
  // Omega = (I_3 - I_1) / I_1 omega_3: (omega_1, omega_2) turns at Omega (here -1 rad/s for
  // omega_3 = 2 rad/s). Measured from the unwrapped angle over 10 periods at dt = 0.01 s
  // (|omega| dt = 0.02): relative error 1.0e-6; checked to 0.5 %. The splitting does not keep
  // omega_3 and |omega_perp| exactly (the rotations about axes 1 and 2 exchange them): they
  // oscillate by 3.1e-6 and 1.25e-5 relative, checked to 1e-5 and 5e-5.
  const Eigen::Vector3d moments(2.0, 2.0, 1.0);
  const double omega_3 = 2.0, omega_perp = 0.5, dt = 0.01;
  const double rate = (moments.z() - moments.x()) / moments.x() * omega_3;
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(-1.1, Vec3(0.3, 1.0, -0.2).normalized()));
  RigidRotationState s = makeRigidRotationState(q0, q0 * Vec3(omega_perp, 0.0, omega_3), moments);
  const int steps = static_cast<int>(std::round(10.0 * 2.0 * kPi / std::abs(rate) / dt));
  double angle = 0.0, previous = 0.0, axial_error = 0.0, transverse_error = 0.0;
  for (int n = 0; n < steps; ++n)
  {
    freeRotate(s, moments, dt);
    const Vec3 w = bodyAngularVelocity(s, moments);
    const double now = std::atan2(w.y(), w.x());
    double turn = now - previous;
    turn -= 2.0 * kPi * std::round(turn / (2.0 * kPi));
    angle += turn;
    previous = now;
    axial_error = std::max(axial_error, relativeError(w.z(), omega_3));
    transverse_error = std::max(transverse_error, relativeError(std::hypot(w.x(), w.y()), omega_perp));
  }
  const double measured = angle / (steps * dt);
  EXPECT_LT(relativeError(measured, rate), 5e-3) << "measured " << measured << " rad/s, Euler " << rate;
  EXPECT_LT(axial_error, 1e-5);
  EXPECT_LT(transverse_error, 5e-5);
}

TEST(RigidRotation, TimeReversible)
{
  // NO_SQUISH is time-reversible: N steps forward, the momentum flipped, N steps more and the
  // flip undone return to the initial state (to rounding: measured 3.2e-13 free, 1.4e-13 with the
  // torque, after 2 x 2000 steps). Free, and in velocity Verlet with a torque that depends on the
  // orientation (a body axis pulled towards world z).
  const Eigen::Vector3d moments(1.0, 2.5, 3.0);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.7, Vec3(-0.4, 1.0, 0.5).normalized()));
  const RigidRotationState start = makeRigidRotationState(q0, Vec3(0.3, -1.2, 0.8), moments);
  const auto restoring = [](const RigidRotationState& s) {
    return Vec3(-4.0 * (s.q_body_to_world * Vec3::UnitX()).cross(Vec3::UnitZ()));
  };
  const auto none = [](const RigidRotationState&) { return Vec3(Vec3::Zero()); };
  for (const bool torqued : { false, true })
  {
    RigidRotationState s = start;
    const double dt = 0.01;
    for (int n = 0; n < 2000; ++n)
      verletStep(s, moments, dt, torqued ? restoring : none);
    EXPECT_GT((s.q_body_to_world.coeffs() - start.q_body_to_world.coeffs()).norm(), 0.1);  // it moved
    s.conjugate_momentum = -s.conjugate_momentum;
    for (int n = 0; n < 2000; ++n)
      verletStep(s, moments, dt, torqued ? restoring : none);
    s.conjugate_momentum = -s.conjugate_momentum;
    SCOPED_TRACE(torqued ? "with torque" : "free");
    EXPECT_LT((s.q_body_to_world.coeffs() - start.q_body_to_world.coeffs()).norm(), 1e-10);
    EXPECT_LT((s.conjugate_momentum - start.conjugate_momentum).norm() / start.conjugate_momentum.norm(), 1e-10);
  }
}

TEST(RigidRotation, ConstantTorqueSpinsUpAboutAPrincipalAxis)
{
  // A body at rest under a constant torque tau along its principal axis k keeps turning about that
  // axis, omega = tau t / I_k (closed form), through velocity-Verlet steps, and turns by the angle
  // tau t^2 / (2 I_k) about it (velocity Verlet is exact at constant acceleration). Measured
  // 1e-15 .. 8e-15 relative in omega, 1e-15 rad in the orientation; checked to 1e-12.
  const Eigen::Vector3d moments(1.0, 2.0, 3.0);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.4, Vec3(1.0, -1.0, 2.0).normalized()));
  for (int k = 0; k < 3; ++k)
  {
    RigidRotationState s = makeRigidRotationState(q0, Vec3::Zero(), moments);
    const Vec3 axis_world = q0 * Vec3::Unit(k);
    const double tau = 0.3, dt = 1e-3;
    const int steps = 1000;
    for (int n = 0; n < steps; ++n)
      verletStep(s, moments, dt, [&](const RigidRotationState&) { return Vec3(tau * axis_world); });
    const double t = steps * dt;
    const Vec3 omega = worldAngularVelocity(s, moments);
    SCOPED_TRACE("axis " + std::to_string(k + 1));
    EXPECT_LT((omega - tau * t / moments[k] * axis_world).norm() / (tau * t / moments[k]), 1e-12);
    const Eigen::Quaterniond expected = Eigen::Quaterniond(Eigen::AngleAxisd(tau * t * t / (2.0 * moments[k]), axis_world)) * q0;
    EXPECT_LT(s.q_body_to_world.angularDistance(expected), 1e-12);
  }
}

TEST(RigidRotation, StateRoundTrip)
{
  // The state's read-backs invert its construction: omega_world and L_world = R I R^T omega.
  const Eigen::Vector3d moments(0.5, 1.5, 2.0);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(2.0, Vec3(0.1, 0.9, -0.4).normalized()));
  const Vec3 omega(0.7, -0.2, 1.3);
  const RigidRotationState s = makeRigidRotationState(Eigen::Quaterniond(2.0 * q.coeffs()), omega, moments);
  EXPECT_NEAR(s.q_body_to_world.norm(), 1.0, 1e-15);
  EXPECT_NEAR(s.conjugate_momentum.dot(Eigen::Vector4d(s.q_body_to_world.w(), s.q_body_to_world.x(),
                                                       s.q_body_to_world.y(), s.q_body_to_world.z())),
              0.0, 1e-14);
  EXPECT_LT((worldAngularVelocity(s, moments) - omega).norm(), 1e-14);
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const Vec3 l = r * moments.asDiagonal() * r.transpose() * omega;
  EXPECT_LT((worldAngularMomentum(s) - l).norm(), 1e-14);
  EXPECT_NEAR(rotationalKineticEnergyJ(s, moments), 0.5 * omega.dot(l), 1e-14);
}

TEST(RigidRotation, BadInputNamesTheField)
{
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d moments(1.0, 2.0, 3.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  expectInvalid([&] { makeRigidRotationState(Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0), Vec3::Zero(), moments); },
                "q_body_to_world");
  expectInvalid([&] { makeRigidRotationState(Eigen::Quaterniond(nan, 0.0, 0.0, 1.0), Vec3::Zero(), moments); },
                "q_body_to_world");
  expectInvalid([&] { makeRigidRotationState(q, Vec3(0.0, inf, 0.0), moments); }, "angular_velocity_world_radps");
  for (const double bad : { 0.0, -1.0, nan, inf })
  {
    const Eigen::Vector3d bad_moments(1.0, bad, 3.0);
    expectInvalid([&] { makeRigidRotationState(q, Vec3::Zero(), bad_moments); }, "principal_moments_kgm2[1]");
    RigidRotationState s = makeRigidRotationState(q, Vec3(0.0, 0.0, 1.0), moments);
    expectInvalid([&] { freeRotate(s, bad_moments, 0.01); }, "principal_moments_kgm2[1]");
  }
  RigidRotationState s = makeRigidRotationState(q, Vec3(0.0, 0.0, 1.0), moments);
  expectInvalid([&] { freeRotate(s, moments, nan); }, "dt_s");
  expectInvalid([&] { kickTorque(s, Vec3(nan, 0.0, 0.0), 0.01); }, "torque_world_nm");
  expectInvalid([&] { kickTorque(s, Vec3::UnitX(), inf); }, "duration_s");
}
}  // namespace
}  // namespace ice_ridge_dem
