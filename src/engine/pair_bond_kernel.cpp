// Compiled for the host's vector unit (CMakeLists.txt) and without contraction into fused
// multiply-adds, so that every lane rounds as the scalar code would: results do not depend on
// where a bond falls in a block or a SIMD register, and so not on the thread count.
#include "ice_ridge_dem/engine/pair_bond_kernel.h"

#include <cmath>
#include <limits>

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

/// The kinematics of a pair at its contact point (physics.md section 1): i's centre is at d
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

/// The contact constants of a kernel.
struct ContactConstants
{
  explicit ContactConstants(const PairBondKernelParams& p)
    : e_eff(p.youngs_modulus_eff_pa)
    , g_eff(p.shear_modulus_eff_pa)
    , damping_factor(p.damping_factor)
    , tangential_ratio(p.tangential_damping_ratio)
    , mu(p.friction)
    , mu_r(p.rolling_friction)
    // A loop-invariant switch as a number, so that the loop stays one vectorisable select chain:
    // the normal force is clamped below `clamp_below` (-inf: never).
    , clamp_below(p.clamp_normal_force ? 0.0 : -std::numeric_limits<double>::infinity())
    , dt(p.increment_dt_s)
  {
  }
  double e_eff, g_eff, damping_factor, tangential_ratio, mu, mu_r, clamp_below, dt;
};

/// One lane's Hertz-Mindlin contact (hertzMindlinContact), every branch as a select; all zero
/// (and the history forgotten) when it does not touch.
struct LaneContact
{
  double normal_force, ftx, fty, ftz, rolling, elastic, damping_power, friction_power, hx, hy, hz;
};

[[gnu::always_inline]] inline LaneContact laneContact(const ContactConstants& cc, const LaneKinematics& kin,
                                                      bool touch, double radius_eff, double mass_eff, double hx0,
                                                      double hy0, double hz0)
{
  const double nx = kin.nx, ny = kin.ny, nz = kin.nz, vn = kin.vn, vtx = kin.vtx, vty = kin.vty, vtz = kin.vtz;
  const double delta = touch ? kin.overlap : 0.0;
  const double sqrt_r_delta = std::sqrt(radius_eff * delta);
  const double stiff_n = 2.0 * cc.e_eff * sqrt_r_delta, stiff_t = 8.0 * cc.g_eff * sqrt_r_delta;
  const double c_n = cc.damping_factor * std::sqrt(stiff_n * mass_eff);
  const double c_t = c_n * cc.tangential_ratio;
  const double f_elastic = (2.0 / 3.0) * stiff_n * delta;
  const double f_damped = f_elastic - c_n * vn;
  const bool clamped = f_damped < cc.clamp_below;
  const double f_normal = clamped ? 0.0 : f_damped;
  const double normal_damping_power = clamped ? f_elastic * vn : c_n * vn * vn;
  // History rotated rigidly into the tangent plane, then incremented.
  const double h_sq = hx0 * hx0 + hy0 * hy0 + hz0 * hz0;
  const double h_n = hx0 * nx + hy0 * ny + hz0 * nz;
  const double px = hx0 - h_n * nx, py = hy0 - h_n * ny, pz = hz0 - h_n * nz;
  const double p_sq = px * px + py * py + pz * pz;
  const double keep = p_sq > 0.0 ? std::sqrt(h_sq / (p_sq > 0.0 ? p_sq : 1.0)) : 0.0;
  double hx = px * keep + vtx * cc.dt, hy = py * keep + vty * cc.dt, hz = pz * keep + vtz * cc.dt;
  double ftx = -stiff_t * hx, fty = -stiff_t * hy, ftz = -stiff_t * hz;
  const double cap = cc.mu * std::abs(f_normal);
  const double ft_sq = ftx * ftx + fty * fty + ftz * ftz;
  const bool sliding = ft_sq > cap * cap;
  const double to_cap = sliding ? cap / std::sqrt(sliding ? ft_sq : 1.0) : 1.0;
  ftx *= to_cap;
  fty *= to_cap;
  ftz *= to_cap;
  hx *= to_cap;  // sliding: the history that gives the capped force; else times 1, unchanged
  hy *= to_cap;
  hz *= to_cap;
  const double elastic = 0.4 * f_elastic * delta + 0.5 * stiff_t * (hx * hx + hy * hy + hz * hz);
  const double friction_power = sliding ? -(ftx * vtx + fty * vty + ftz * vtz) : 0.0;
  const double damping_power =
      sliding ? normal_damping_power : normal_damping_power + c_t * (vtx * vtx + vty * vty + vtz * vtz);
  ftx = sliding ? ftx : ftx - c_t * vtx;
  fty = sliding ? fty : fty - c_t * vty;
  ftz = sliding ? ftz : ftz - c_t * vtz;
  LaneContact out;
  out.normal_force = touch ? f_normal : 0.0;
  out.ftx = touch ? ftx : 0.0;
  out.fty = touch ? fty : 0.0;
  out.ftz = touch ? ftz : 0.0;
  out.rolling = touch && f_elastic > 0.0 ? cc.mu_r * f_elastic : 0.0;
  out.elastic = touch ? elastic : 0.0;
  out.damping_power = touch ? damping_power : 0.0;
  out.friction_power = touch ? friction_power : 0.0;
  out.hx = touch ? hx : 0.0;  // a contact that does not touch forgets its history
  out.hy = touch ? hy : 0.0;
  out.hz = touch ? hz : 0.0;
  return out;
}
}  // namespace

void combinePairLoads(PairBondBlock& block, std::size_t q, double nx, double ny, double nz)
{
  combine(block, q, nx, ny, nz);
}

void pairBondKernel(const PairBondKernelParams& params, PairBondBlock& block, const PairBondColumns& bonds,
                    std::size_t count)
{
  PairBondBlock& b = block;
  const ContactConstants cc(params);
  // A loop-invariant switch as a number: a compressive normal force counts -compression_sign
  // times (1: |F_n|, 0: max(F_n, 0)).
  const double compression_sign = params.compression_counts ? 1.0 : 0.0;
  const double s_n = params.bond_normal_stiffness_npm3, s_t = params.bond_shear_stiffness_npm3;
  const double inv_beta_sq = params.inverse_shear_factor_sq;
  const double dt = params.increment_dt_s;
  const double bound_margin = params.bound_margin;
  double* __restrict nf = bonds.normal_force;
  double* __restrict tw = bonds.twist;
  double* __restrict sx = bonds.shear_x;
  double* __restrict sy = bonds.shear_y;
  double* __restrict sz = bonds.shear_z;
  double* __restrict bx = bonds.bend_x;
  double* __restrict by = bonds.bend_y;
  double* __restrict bz = bonds.bend_z;
  double* __restrict ox = bonds.frame_x;
  double* __restrict oy = bonds.frame_y;
  double* __restrict oz = bonds.frame_z;
  const double* __restrict area = bonds.area;
  const double* __restrict j_tt = bonds.bending_inertia;
  const double* __restrict j_nn = bonds.polar_inertia;
  const double* __restrict inv_a = bonds.inverse_area;
  const double* __restrict inv_ar = bonds.inverse_area_radius;
  const double* __restrict max_sep = bonds.max_separation;
  const double* __restrict damage = bonds.damage;
  const double* __restrict strength = bonds.strength;
  const double* __restrict has_contact = bonds.has_contact;
  const double* __restrict radius_eff = bonds.radius_eff;
  const double* __restrict mass_eff = bonds.mass_eff;
  double* __restrict hist_x = bonds.history_x;
  double* __restrict hist_y = bonds.history_y;
  double* __restrict hist_z = bonds.history_z;
  double* __restrict touching = bonds.touching;

#pragma omp simd
  for (std::size_t k = 0; k < count; ++k)
  {
    const LaneKinematics kin = laneKinematics(b.dx[k], b.dy[k], b.dz[k], b.radius_i[k], b.radius_j[k], b.dvx[k],
                                              b.dvy[k], b.dvz[k], b.wix[k], b.wiy[k], b.wiz[k], b.wjx[k],
                                              b.wjy[k], b.wjz[k]);
    const double nx = kin.nx, ny = kin.ny, nz = kin.nz, vn = kin.vn, vtx = kin.vtx, vty = kin.vty, vtz = kin.vtz;
    b.arm_i[k] = kin.ai;
    b.arm_j[k] = kin.aj;
    // The pair contact loop's test, so that a contact handed back by a failed bond agrees with it
    // (for a wall, r - distance > 0 there: the same up to the last bit of |d|). A bonded pair
    // that is not a contact candidate is farther apart than the skin and fails it too, unless
    // both bodies are kinematic (no contact at all, as in the contact loops).
    const double r_sum = b.radius_i[k] + b.radius_j[k];
    // (& rather than &&: no branch, so that the loop still vectorises)
    const bool touch = (has_contact[k] != 0.0) & (kin.dist_sq < r_sum * r_sum);
    const LaneContact con = laneContact(cc, kin, touch, radius_eff[k], mass_eff[k], hist_x[k], hist_y[k], hist_z[k]);
    touching[k] = touch ? 1.0 : 0.0;
    b.contact_normal_force[k] = con.normal_force;
    b.ftx[k] = con.ftx;
    b.fty[k] = con.fty;
    b.ftz[k] = con.ftz;
    b.rolling[k] = con.rolling;
    b.elastic_energy[k] = con.elastic;
    b.damping_power[k] = con.damping_power;
    b.friction_power[k] = con.friction_power;
    hist_x[k] = con.hx;
    hist_y[k] = con.hy;
    hist_z[k] = con.hz;

    // Bond: rigid rotation of the stored frame (rotateBondTrial), without a square root.
    const double wx = oy[k] * nz - oz[k] * ny, wy = oz[k] * nx - ox[k] * nz, wz = ox[k] * ny - oy[k] * nx;
    const double c = ox[k] * nx + oy[k] * ny + oz[k] * nz;
    const bool rotate = (wx * wx + wy * wy + wz * wz) != 0.0 && c > -1.0;
    const double f = 1.0 / (rotate ? 1.0 + c : 1.0);
    const double ws = f * (wx * sx[k] + wy * sy[k] + wz * sz[k]);
    const double s1x = c * sx[k] + (wy * sz[k] - wz * sy[k]) + ws * wx;
    const double s1y = c * sy[k] + (wz * sx[k] - wx * sz[k]) + ws * wy;
    const double s1z = c * sz[k] + (wx * sy[k] - wy * sx[k]) + ws * wz;
    const double wb = f * (wx * bx[k] + wy * by[k] + wz * bz[k]);
    const double b1x = c * bx[k] + (wy * bz[k] - wz * by[k]) + wb * wx;
    const double b1y = c * by[k] + (wz * bx[k] - wx * bz[k]) + wb * wy;
    const double b1z = c * bz[k] + (wx * by[k] - wy * bx[k]) + wb * wz;
    double shx = rotate ? s1x : sx[k], shy = rotate ? s1y : sy[k], shz = rotate ? s1z : sz[k];
    double bex = rotate ? b1x : bx[k], bey = rotate ? b1y : by[k], bez = rotate ? b1z : bz[k];
    ox[k] = nx;
    oy[k] = ny;
    oz[k] = nz;
    // Potyondy-Cundall increment (incrementBondTrial).
    const double rx = b.wix[k] - b.wjx[k], ry = b.wiy[k] - b.wjy[k], rz = b.wiz[k] - b.wjz[k];
    const double rn = rx * nx + ry * ny + rz * nz;
    const double rtx = rx - rn * nx, rty = ry - rn * ny, rtz = rz - rn * nz;
    const double normal_force = nf[k] + s_n * area[k] * vn * dt;
    const double shear_step = s_t * area[k] * dt;
    shx -= shear_step * vtx;
    shy -= shear_step * vty;
    shz -= shear_step * vtz;
    const double twist = tw[k] - s_t * j_nn[k] * rn * dt;
    const double bend_step = s_n * j_tt[k] * dt;
    bex -= bend_step * rtx;
    bey -= bend_step * rty;
    bez -= bend_step * rtz;
    nf[k] = normal_force;
    tw[k] = twist;
    sx[k] = shx;
    sy[k] = shy;
    sz[k] = shz;
    bx[k] = bex;
    by[k] = bey;
    bz[k] = bez;
    // The 1-norm bound of bondStressSurelyAtMost against bondDamageThresholdPa.
    const double onset_or_max = s_n * max_sep[k];  // std::max by value: no reference to vectorise
    const double threshold = onset_or_max > strength[k] ? onset_or_max : strength[k];
    const double counted_compression = -compression_sign * normal_force;
    const double normal_part = normal_force > counted_compression ? normal_force : counted_compression;
    const double sigma = inv_a[k] * normal_part + 4.0 * inv_ar[k] * (std::abs(bex) + std::abs(bey) + std::abs(bez));
    const double tau = inv_a[k] * (std::abs(shx) + std::abs(shy) + std::abs(shz)) + 2.0 * inv_ar[k] * std::abs(twist);
    b.needs_exact[k] = sigma * sigma + inv_beta_sq * tau * tau <= bound_margin * threshold * threshold ? 0.0 : 1.0;
    // Transmitted loads at the current damage.
    const double intact = 1.0 - damage[k];
    b.fbx[k] = intact * (shx - normal_force * nx);
    b.fby[k] = intact * (shy - normal_force * ny);
    b.fbz[k] = intact * (shz - normal_force * nz);
    b.mx[k] = intact * (twist * nx + bex);
    b.my[k] = intact * (twist * ny + bey);
    b.mz[k] = intact * (twist * nz + bez);
    combine(b, k, nx, ny, nz);
  }
}

void pairContactKernel(const PairBondKernelParams& params, PairContactBlock& block, std::size_t count)
{
  PairContactBlock& b = block;
  const ContactConstants cc(params);
#pragma omp simd
  for (std::size_t k = 0; k < count; ++k)
  {
    const LaneKinematics kin = laneKinematics(b.dx[k], b.dy[k], b.dz[k], b.radius_i[k], b.radius_j[k], b.dvx[k],
                                              b.dvy[k], b.dvz[k], b.wix[k], b.wiy[k], b.wiz[k], b.wjx[k],
                                              b.wjy[k], b.wjz[k]);
    const LaneContact con = laneContact(cc, kin, true, b.radius_eff[k], b.mass_eff[k], b.hx[k], b.hy[k], b.hz[k]);
    b.hx[k] = con.hx;
    b.hy[k] = con.hy;
    b.hz[k] = con.hz;
    // The pair's loads: F = F_N n + F_t on i; (-arm n) x F_t = arm F_t x n on each side.
    b.fx[k] = con.normal_force * kin.nx + con.ftx;
    b.fy[k] = con.normal_force * kin.ny + con.fty;
    b.fz[k] = con.normal_force * kin.nz + con.ftz;
    const double px = con.fty * kin.nz - con.ftz * kin.ny, py = con.ftz * kin.nx - con.ftx * kin.nz,
                 pz = con.ftx * kin.ny - con.fty * kin.nx;
    b.tix[k] = kin.ai * px, b.tiy[k] = kin.ai * py, b.tiz[k] = kin.ai * pz;
    b.tjx[k] = kin.aj * px, b.tjy[k] = kin.aj * py, b.tjz[k] = kin.aj * pz;
    b.rolling_i[k] = con.rolling * kin.ai;
    b.rolling_j[k] = con.rolling * kin.aj;
    b.elastic_energy[k] = con.elastic;
    b.damping_power[k] = con.damping_power;
    b.friction_power[k] = con.friction_power;
  }
}
}  // namespace ice_ridge_dem
