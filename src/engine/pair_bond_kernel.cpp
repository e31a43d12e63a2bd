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
}  // namespace

void combinePairLoads(PairBondBlock& block, std::size_t q, double nx, double ny, double nz)
{
  combine(block, q, nx, ny, nz);
}

void pairBondKernel(const PairBondKernelParams& params, PairBondBlock& block, const PairBondColumns& bonds,
                    std::size_t count)
{
  PairBondBlock& b = block;
  const double e_eff = params.youngs_modulus_eff_pa, g_eff = params.shear_modulus_eff_pa;
  const double damping_factor = params.damping_factor, tangential_ratio = params.tangential_damping_ratio;
  const double mu = params.friction, mu_r = params.rolling_friction;
  // Loop-invariant switches as numbers, so that the loop stays one vectorisable select chain:
  // the normal force is clamped below `clamp_below` (-inf: never), and a compressive normal force
  // counts -compression_sign times (1: |F_n|, 0: max(F_n, 0)).
  const double clamp_below = params.clamp_normal_force ? 0.0 : -std::numeric_limits<double>::infinity();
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
  const double* __restrict radius_eff = bonds.radius_eff;
  const double* __restrict mass_eff = bonds.mass_eff;
  double* __restrict hist_x = bonds.history_x;
  double* __restrict hist_y = bonds.history_y;
  double* __restrict hist_z = bonds.history_z;
  double* __restrict touching = bonds.touching;

#pragma omp simd
  for (std::size_t k = 0; k < count; ++k)
  {
    // Kinematics at the contact point (World's pairKinematics).
    const double dist_sq = b.dx[k] * b.dx[k] + b.dy[k] * b.dy[k] + b.dz[k] * b.dz[k];
    const double dist = std::sqrt(dist_sq);
    const double inv_dist = 1.0 / dist;
    const double nx = b.dx[k] * inv_dist, ny = b.dy[k] * inv_dist, nz = b.dz[k] * inv_dist;
    const double overlap = b.radius_i[k] + b.radius_j[k] - dist;
    const double ai = b.radius_i[k] - 0.5 * overlap, aj = b.radius_j[k] - 0.5 * overlap;
    const double ax = ai * b.wix[k] + aj * b.wjx[k];
    const double ay = ai * b.wiy[k] + aj * b.wjy[k];
    const double az = ai * b.wiz[k] + aj * b.wjz[k];
    const double vx = b.dvx[k] - (ay * nz - az * ny);
    const double vy = b.dvy[k] - (az * nx - ax * nz);
    const double vz = b.dvz[k] - (ax * ny - ay * nx);
    const double vn = vx * nx + vy * ny + vz * nz;
    const double vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;
    b.arm_i[k] = ai;
    b.arm_j[k] = aj;

    // Hertz-Mindlin (hertzMindlinContact), every branch as a select.
    // The pair contact loop's test, so that a contact handed back by a failed bond agrees with it
    // (for a wall, r - distance > 0 there: the same up to the last bit of |d|). A bonded pair
    // that is not a contact candidate is farther apart than the skin: it fails this test too.
    const double r_sum = b.radius_i[k] + b.radius_j[k];
    const bool touch = dist_sq < r_sum * r_sum;
    const double delta = touch ? overlap : 0.0;
    const double sqrt_r_delta = std::sqrt(radius_eff[k] * delta);
    const double stiff_n = 2.0 * e_eff * sqrt_r_delta, stiff_t = 8.0 * g_eff * sqrt_r_delta;
    const double c_n = damping_factor * std::sqrt(stiff_n * mass_eff[k]);
    const double c_t = c_n * tangential_ratio;
    const double f_elastic = (2.0 / 3.0) * stiff_n * delta;
    const double f_damped = f_elastic - c_n * vn;
    const bool clamped = f_damped < clamp_below;
    const double f_normal = clamped ? 0.0 : f_damped;
    const double normal_damping_power = clamped ? f_elastic * vn : c_n * vn * vn;
    // History rotated rigidly into the tangent plane, then incremented.
    const double hx0 = hist_x[k], hy0 = hist_y[k], hz0 = hist_z[k];
    const double h_sq = hx0 * hx0 + hy0 * hy0 + hz0 * hz0;
    const double h_n = hx0 * nx + hy0 * ny + hz0 * nz;
    const double px = hx0 - h_n * nx, py = hy0 - h_n * ny, pz = hz0 - h_n * nz;
    const double p_sq = px * px + py * py + pz * pz;
    const double keep = p_sq > 0.0 ? std::sqrt(h_sq / (p_sq > 0.0 ? p_sq : 1.0)) : 0.0;
    double hx = px * keep + vtx * dt, hy = py * keep + vty * dt, hz = pz * keep + vtz * dt;
    double ftx = -stiff_t * hx, fty = -stiff_t * hy, ftz = -stiff_t * hz;
    const double cap = mu * std::abs(f_normal);
    const double ft_sq = ftx * ftx + fty * fty + ftz * ftz;
    const bool sliding = ft_sq > cap * cap;
    const double to_cap = sliding ? cap / std::sqrt(sliding ? ft_sq : 1.0) : 1.0;
    ftx *= to_cap;
    fty *= to_cap;
    ftz *= to_cap;
    const double stiff_t_or_1 = stiff_t > 0.0 ? stiff_t : 1.0;  // no division by zero in any lane
    hx = sliding ? -ftx / stiff_t_or_1 : hx;
    hy = sliding ? -fty / stiff_t_or_1 : hy;
    hz = sliding ? -ftz / stiff_t_or_1 : hz;
    const double elastic = 0.4 * f_elastic * delta + 0.5 * stiff_t * (hx * hx + hy * hy + hz * hz);
    const double friction_power = sliding ? -(ftx * vtx + fty * vty + ftz * vtz) : 0.0;
    const double damping_power =
        sliding ? normal_damping_power : normal_damping_power + c_t * (vtx * vtx + vty * vty + vtz * vtz);
    ftx = sliding ? ftx : ftx - c_t * vtx;
    fty = sliding ? fty : fty - c_t * vty;
    ftz = sliding ? ftz : ftz - c_t * vtz;
    touching[k] = touch ? 1.0 : 0.0;
    b.contact_normal_force[k] = touch ? f_normal : 0.0;
    b.ftx[k] = touch ? ftx : 0.0;
    b.fty[k] = touch ? fty : 0.0;
    b.ftz[k] = touch ? ftz : 0.0;
    b.rolling[k] = touch && f_elastic > 0.0 ? mu_r * f_elastic : 0.0;
    b.elastic_energy[k] = touch ? elastic : 0.0;
    b.damping_power[k] = touch ? damping_power : 0.0;
    b.friction_power[k] = touch ? friction_power : 0.0;
    hist_x[k] = touch ? hx : 0.0;  // a contact that does not touch forgets its history
    hist_y[k] = touch ? hy : 0.0;
    hist_z[k] = touch ? hz : 0.0;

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
}  // namespace ice_ridge_dem
