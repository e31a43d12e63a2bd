// Compiled for the host's vector unit (CMakeLists.txt) and without contraction into fused
// multiply-adds, so that every lane rounds as the scalar code would: results do not depend on
// where a bond falls in a block or a SIMD register, and so not on the thread count.
#include "ice_ridge_dem/engine/pair_bond_kernel.h"

#include <cmath>

#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/contact_law.h"

// A portable build (RIDGE_NATIVE_KERNEL off: an install built for any x86-64) still runs the two
// kernels at the host's vector width: GCC compiles each for x86-64-v4 (AVX-512), x86-64-v3 (AVX2)
// and the baseline, and the loader picks the one the CPU runs (target_clones, an ifunc). Every
// clone rounds as the scalar code does (no contraction, above), so the results do not depend on
// the clone picked.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RIDGE_NATIVE_KERNEL)
#define RIDGE_KERNEL_CLONES [[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#else
#define RIDGE_KERNEL_CLONES
#endif

namespace ice_ridge_dem
{
namespace
{
// The force on i is F_N n + F_t + F_bond at the contact point; (-arm n) x F = arm F x n on each
// side (the normal parts add no torque), and the bond's moment acts on i and, reversed, on j.
inline void combine(PairBondBlock& b, std::size_t k, double nx, double ny, double nz)
{
  const double sx = b.ftx[k] + b.fbx[k], sy = b.fty[k] + b.fby[k], sz = b.ftz[k] + b.fbz[k];
  b.fx[k] = b.contact_normal_force[k] * nx + b.ftx[k] + b.fbx[k];
  b.fy[k] = b.contact_normal_force[k] * ny + b.fty[k] + b.fby[k];
  b.fz[k] = b.contact_normal_force[k] * nz + b.ftz[k] + b.fbz[k];
  const double px = sy * nz - sz * ny, py = sz * nx - sx * nz, pz = sx * ny - sy * nx;
  b.tix[k] = b.arm_i[k] * px + b.mx[k];
  b.tiy[k] = b.arm_i[k] * py + b.my[k];
  b.tiz[k] = b.arm_i[k] * pz + b.mz[k];
  b.tjx[k] = b.arm_j[k] * px - b.mx[k];
  b.tjy[k] = b.arm_j[k] * py - b.my[k];
  b.tjz[k] = b.arm_j[k] * pz - b.mz[k];
  b.rolling_i[k] = b.rolling[k] * b.arm_i[k];
  b.rolling_j[k] = b.rolling[k] * b.arm_j[k];
}

/// The kinematics of a pair at its contact point (docs/model.md section 1): i's centre is at d
/// from j's, dv = v_i - v_j, w the angular velocities.
struct LaneKinematics
{
  double dist_sq, nx, ny, nz, overlap, ai, aj, vn, vtx, vty, vtz;
};

[[gnu::always_inline]] inline LaneKinematics laneKinematics(double dx, double dy, double dz, double radius_i,
                                                            double radius_j, double dvx, double dvy, double dvz,
                                                            double wix, double wiy, double wiz, double wjx,
                                                            double wjy, double wjz)
{
  LaneKinematics k;
  k.dist_sq = dx * dx + dy * dy + dz * dz;
  const double dist = std::sqrt(k.dist_sq);
  const double inv_dist = 1.0 / dist;
  k.nx = dx * inv_dist, k.ny = dy * inv_dist, k.nz = dz * inv_dist;
  k.overlap = radius_i + radius_j - dist;
  k.ai = radius_i - 0.5 * k.overlap, k.aj = radius_j - 0.5 * k.overlap;
  const double ax = k.ai * wix + k.aj * wjx;
  const double ay = k.ai * wiy + k.aj * wjy;
  const double az = k.ai * wiz + k.aj * wjz;
  const double vx = dvx - (ay * k.nz - az * k.ny);
  const double vy = dvy - (az * k.nx - ax * k.nz);
  const double vz = dvz - (ax * k.ny - ay * k.nx);
  k.vn = vx * k.nx + vy * k.ny + vz * k.nz;
  k.vtx = vx - k.vn * k.nx, k.vty = vy - k.vn * k.ny, k.vtz = vz - k.vn * k.nz;
  return k;
}

/// Lane k's bond (bond_law.h): the rigid rotation of the stored frame onto the pair's normal, the
/// increment, the cheap bound on the stress, and the loads at the current damage; the columns
/// updated in place. (A function of its own, so that its structs are not the simd loop's
/// privatised locals: they stay in registers and the loop vectorises.)
[[gnu::always_inline]] inline void bondLane(PairBondBlock& b, const PairBondColumns& bonds, std::size_t k,
                                            const LaneKinematics& kin, double s_n, double s_t, double inv_beta_sq,
                                            double compression_sign, double bound_margin, double dt)
{
  const Vec3Of<double> n{ kin.nx, kin.ny, kin.nz }, vt{ kin.vtx, kin.vty, kin.vtz };
  const BondLoadsOf<double> stored{ bonds.normal_force[k],
                                    { bonds.shear_x[k], bonds.shear_y[k], bonds.shear_z[k] },
                                    bonds.twist[k],
                                    { bonds.bend_x[k], bonds.bend_y[k], bonds.bend_z[k] } };
  const BondLoadsOf<double> rotated =
      rotatedBondLoads(stored, Vec3Of<double>{ bonds.frame_x[k], bonds.frame_y[k], bonds.frame_z[k] }, n);
  bonds.frame_x[k] = n.x;
  bonds.frame_y[k] = n.y;
  bonds.frame_z[k] = n.z;
  const Vec3Of<double> spin{ b.wix[k] - b.wjx[k], b.wiy[k] - b.wjy[k], b.wiz[k] - b.wjz[k] };
  const BondSection section = bondSection(bonds.bond_radius[k]);
  const BondLoadsOf<double> loads = incrementedBondLoads(rotated, section.area_m2, section.bending_inertia_m4,
                                                         section.polar_inertia_m4, s_n, s_t, n, kin.vn, vt, spin, dt);
  bonds.normal_force[k] = loads.normal_force_n;
  bonds.twist[k] = loads.twist_moment_nm;
  bonds.shear_x[k] = loads.shear_force_n.x;
  bonds.shear_y[k] = loads.shear_force_n.y;
  bonds.shear_z[k] = loads.shear_force_n.z;
  bonds.bend_x[k] = loads.bending_moment_nm.x;
  bonds.bend_y[k] = loads.bending_moment_nm.y;
  bonds.bend_z[k] = loads.bending_moment_nm.z;
  const double threshold = bondDamageThresholdPa(bonds.max_separation[k], s_n, bonds.strength[k]);
  const double bound_sq = bondStressBoundSqPa2(loads, section.inverse_area_per_m2, section.inverse_area_radius_per_m3,
                                               inv_beta_sq, compression_sign);
  b.needs_exact[k] = bound_sq <= bound_margin * threshold * threshold ? 0.0 : 1.0;
  const TransmittedBondLoads<double> transmitted = transmittedBondLoads(loads, n, bonds.damage[k]);
  b.fbx[k] = transmitted.force_n.x;
  b.fby[k] = transmitted.force_n.y;
  b.fbz[k] = transmitted.force_n.z;
  b.mx[k] = transmitted.moment_nm.x;
  b.my[k] = transmitted.moment_nm.y;
  b.mz[k] = transmitted.moment_nm.z;
}
}  // namespace

void combinePairLoads(PairBondBlock& block, std::size_t q, double nx, double ny, double nz)
{
  combine(block, q, nx, ny, nz);
}

RIDGE_KERNEL_CLONES void pairBondKernel(const PairBondKernelParams& params, PairBondBlock& block,
                                        const PairBondColumns& bonds, std::size_t count)
{
  PairBondBlock& b = block;
  const HertzMindlinParams& contact = params.contact;
  // A loop-invariant switch as a number: a compressive normal force counts compression_sign
  // times (1: |F_n|, 0: max(F_n, 0)).
  const double compression_sign = params.compression_counts ? 1.0 : 0.0;
  const double s_n = params.bond_normal_stiffness_npm3, s_t = params.bond_shear_stiffness_npm3;
  const double inv_beta_sq = params.inverse_shear_factor_sq;
  const double dt = params.increment_dt_s;
  const double bound_margin = params.bound_margin;

#pragma omp simd
  for (std::size_t k = 0; k < count; ++k)
  {
    const LaneKinematics kin = laneKinematics(b.dx[k], b.dy[k], b.dz[k], b.radius_i[k], b.radius_j[k], b.dvx[k],
                                              b.dvy[k], b.dvz[k], b.wix[k], b.wiy[k], b.wiz[k], b.wjx[k],
                                              b.wjy[k], b.wjz[k]);
    b.arm_i[k] = kin.ai;
    b.arm_j[k] = kin.aj;
    // The pair contact loop's test, so that a contact handed back by a failed bond agrees with it
    // (for a wall, r - distance > 0 there: the same up to the last bit of |d|). A bonded pair
    // that is not a contact candidate (farther apart than the skin, or two kinematic bodies: no
    // contact at all, as in the contact loops) comes with has_contact 0.
    const double r_sum = b.radius_i[k] + b.radius_j[k];
    // (& rather than &&: no branch, so that the loop still vectorises)
    const bool touch = (b.has_contact[k] != 0.0) & (kin.dist_sq < r_sum * r_sum);
    const HertzMindlinResult<double, bool> con =
        hertzMindlinLaw(contact, touch, kin.overlap, Vec3Of<double>{ kin.nx, kin.ny, kin.nz }, kin.vn,
                        Vec3Of<double>{ kin.vtx, kin.vty, kin.vtz }, b.radius_eff[k], b.mass_eff[k],
                        Vec3Of<double>{ b.hx[k], b.hy[k], b.hz[k] }, dt);
    b.touching[k] = touch ? 1.0 : 0.0;
    b.contact_normal_force[k] = con.normal_force_n;
    b.ftx[k] = con.tangential_force_n.x;
    b.fty[k] = con.tangential_force_n.y;
    b.ftz[k] = con.tangential_force_n.z;
    b.rolling[k] = rollingResistancePerArmN(contact.rolling_friction, con.elastic_normal_force_n);
    b.elastic_energy[k] = con.elastic_energy_j;
    b.damping_power[k] = con.damping_power_w;
    b.friction_power[k] = con.friction_power_w;
    b.hx[k] = con.history_m.x;
    b.hy[k] = con.history_m.y;
    b.hz[k] = con.history_m.z;

    bondLane(b, bonds, k, kin, s_n, s_t, inv_beta_sq, compression_sign, bound_margin, dt);
    combine(b, k, kin.nx, kin.ny, kin.nz);
  }
}

RIDGE_KERNEL_CLONES void pairContactKernel(const PairBondKernelParams& params, PairContactBlock& block,
                                           std::size_t count)
{
  PairContactBlock& b = block;
  const HertzMindlinParams& contact = params.contact;
  const double dt = params.increment_dt_s;
#pragma omp simd
  for (std::size_t k = 0; k < count; ++k)
  {
    const LaneKinematics kin = laneKinematics(b.dx[k], b.dy[k], b.dz[k], b.radius_i[k], b.radius_j[k], b.dvx[k],
                                              b.dvy[k], b.dvz[k], b.wix[k], b.wiy[k], b.wiz[k], b.wjx[k],
                                              b.wjy[k], b.wjz[k]);
    const HertzMindlinResult<double, bool> con = hertzMindlinLaw(
        contact, true, kin.overlap, Vec3Of<double>{ kin.nx, kin.ny, kin.nz }, kin.vn,
        Vec3Of<double>{ kin.vtx, kin.vty, kin.vtz }, b.radius_eff[k], b.mass_eff[k],
        Vec3Of<double>{ b.hx[k], b.hy[k], b.hz[k] }, dt);
    b.hx[k] = con.history_m.x;
    b.hy[k] = con.history_m.y;
    b.hz[k] = con.history_m.z;
    // The pair's loads: F = F_N n + F_t on i; (-arm n) x F_t = arm F_t x n on each side.
    const Vec3Of<double>& ft = con.tangential_force_n;
    b.fx[k] = con.normal_force_n * kin.nx + ft.x;
    b.fy[k] = con.normal_force_n * kin.ny + ft.y;
    b.fz[k] = con.normal_force_n * kin.nz + ft.z;
    const double px = ft.y * kin.nz - ft.z * kin.ny, py = ft.z * kin.nx - ft.x * kin.nz,
                 pz = ft.x * kin.ny - ft.y * kin.nx;
    b.tix[k] = kin.ai * px, b.tiy[k] = kin.ai * py, b.tiz[k] = kin.ai * pz;
    b.tjx[k] = kin.aj * px, b.tjy[k] = kin.aj * py, b.tjz[k] = kin.aj * pz;
    const double rolling = rollingResistancePerArmN(contact.rolling_friction, con.elastic_normal_force_n);
    b.rolling_i[k] = rolling * kin.ai;
    b.rolling_j[k] = rolling * kin.aj;
    b.elastic_energy[k] = con.elastic_energy_j;
    b.damping_power[k] = con.damping_power_w;
    b.friction_power[k] = con.friction_power_w;
  }
}
}  // namespace ice_ridge_dem
