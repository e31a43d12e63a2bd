// The SIMD pair bond kernel against the scalar laws it vectorises (contact_law.h, bond_law.h):
// the same Hertz-Mindlin contact and the same bond increment, lane by lane, on random states
// that visit every branch (apart, touching, sliding, clamped, rotating frames, both switches).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/contact_law.h"
#include "ice_ridge_dem/engine/pair_bond_kernel.h"

namespace ice_ridge_dem
{
namespace
{
void expectClose(double kernel, double scalar, const char* what, std::size_t lane)
{
  EXPECT_NEAR(kernel, scalar, 1e-11 * (1.0 + std::abs(scalar))) << what << " in lane " << lane;
}

void expectClose(const Vec3& kernel, const Vec3& scalar, const char* what, std::size_t lane)
{
  for (int c = 0; c < 3; ++c)
    expectClose(kernel[c], scalar[c], what, lane);
}

struct Counts
{
  int apart = 0, touching = 0, sliding = 0, exact = 0;
};

Counts compareOnRandomBlock(bool clamp, bool compression_counts, unsigned seed)
{
  Material ice;
  const HertzMindlinParams hm = makeHertzMindlinParams(ice, ice, clamp);
  BondParams bond;
  bond.strength_pa = 2e4;
  bond.shear_factor = 0.7;
  bond.compression_counts = compression_counts;
  const double s_n = bond.normal_stiffness_npm3, s_t = bond.shear_factor * s_n, dt = 1.5e-4;
  const PairBondKernelParams params{ hm.youngs_modulus_eff_pa, hm.shear_modulus_eff_pa, hm.damping_factor,
                                     hm.tangential_damping_ratio, hm.friction, hm.rolling_friction, clamp, s_n, s_t,
                                     1.0 / (bond.shear_factor * bond.shear_factor), compression_counts, dt };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&](double scale) { return Vec3(scale * u(rng), scale * u(rng), scale * u(rng)); };

  constexpr std::size_t n = kBondBlock;
  PairBondBlock block;
  std::vector<double> nf(n), tw(n), sx(n), sy(n), sz(n), bx(n), by(n), bz(n), ox(n), oy(n), oz(n);
  std::vector<double> area(n), j_tt(n), j_nn(n), inv_a(n), inv_ar(n), max_sep(n), damage(n), strength(n);
  std::vector<BondTrial> trial0(n);
  std::vector<Vec3> frame0(n), history0(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double ri = 0.25 + 0.2 * std::abs(u(rng)), rj = 0.25 + 0.2 * std::abs(u(rng));
    const Vec3 dir = vec(1.0).normalized();
    const double gap = k % 5 == 0 ? 1e-3 * std::abs(u(rng)) : -2e-3 * std::abs(u(rng));  // a fifth apart
    const Vec3 d = (ri + rj + gap) * dir;
    block.dx[k] = d.x(), block.dy[k] = d.y(), block.dz[k] = d.z();
    block.radius_i[k] = ri, block.radius_j[k] = rj;
    const Vec3 dv = vec(k % 3 == 0 ? 2.0 : 0.02), wi = vec(0.5), wj = vec(0.5);
    block.dvx[k] = dv.x(), block.dvy[k] = dv.y(), block.dvz[k] = dv.z();
    block.wix[k] = wi.x(), block.wiy[k] = wi.y(), block.wiz[k] = wi.z();
    block.wjx[k] = wj.x(), block.wjy[k] = wj.y(), block.wjz[k] = wj.z();
    block.has_contact[k] = k % 7 == 0 ? 0.0 : 1.0;
    block.radius_eff[k] = effectiveRadiusM(ri, rj);
    block.mass_eff[k] = effectiveMassKg(920.0 * 4.18879 * ri * ri * ri, 920.0 * 4.18879 * rj * rj * rj);
    // Histories tangent to a nearby frame, some large enough to slide.
    const Vec3 h = vec(k % 4 == 0 ? 1e-2 : 1e-5);
    history0[k] = block.has_contact[k] != 0.0 ? Vec3(h - h.dot(dir) * dir) : Vec3::Zero();
    block.hx[k] = history0[k].x(), block.hy[k] = history0[k].y(), block.hz[k] = history0[k].z();
    const BondSection section = bondSection(0.5 * std::min(ri, rj));
    area[k] = section.area_m2, j_tt[k] = section.bending_inertia_m4, j_nn[k] = section.polar_inertia_m4;
    inv_a[k] = section.inverse_area_per_m2, inv_ar[k] = section.inverse_area_radius_per_m3;
    BondTrial t;
    t.normal_force_n = 3e3 * u(rng);
    t.shear_force_n = vec(2e3);
    t.twist_moment_nm = 3e2 * u(rng);
    t.bending_moment_nm = vec(3e2);
    trial0[k] = t;
    nf[k] = t.normal_force_n, tw[k] = t.twist_moment_nm;
    sx[k] = t.shear_force_n.x(), sy[k] = t.shear_force_n.y(), sz[k] = t.shear_force_n.z();
    bx[k] = t.bending_moment_nm.x(), by[k] = t.bending_moment_nm.y(), bz[k] = t.bending_moment_nm.z();
    frame0[k] = k % 6 == 0 ? dir : Vec3(dir + vec(1e-3)).normalized();  // some frames unchanged
    ox[k] = frame0[k].x(), oy[k] = frame0[k].y(), oz[k] = frame0[k].z();
    strength[k] = k % 3 == 0 ? bond.strength_pa : 100.0 * bond.strength_pa;  // weak ones need the exact stress
    max_sep[k] = k % 2 == 0 ? 0.0 : strength[k] / s_n + 5e-6;
    damage[k] = k % 2 == 0 ? 0.0 : 0.2;
  }
  const PairBondColumns columns{ nf.data(),     tw.data(),    sx.data(),   sy.data(),     sz.data(),
                                 bx.data(),     by.data(),    bz.data(),   ox.data(),     oy.data(),
                                 oz.data(),     area.data(),  j_tt.data(), j_nn.data(),   inv_a.data(),
                                 inv_ar.data(), max_sep.data(), damage.data(), strength.data() };
  pairBondKernel(params, block, columns, n);

  Counts counts;
  for (std::size_t k = 0; k < n; ++k)
  {
    // The scalar path of World: kinematics, hertzMindlinContact, rotate, increment, bound.
    const Vec3 d(block.dx[k], block.dy[k], block.dz[k]);
    const double dist = d.norm();
    const Vec3 normal = d / dist;
    const double overlap = block.radius_i[k] + block.radius_j[k] - dist;
    const double ai = block.radius_i[k] - 0.5 * overlap, aj = block.radius_j[k] - 0.5 * overlap;
    const Vec3 wi(block.wix[k], block.wiy[k], block.wiz[k]), wj(block.wjx[k], block.wjy[k], block.wjz[k]);
    const Vec3 v_rel = Vec3(block.dvx[k], block.dvy[k], block.dvz[k]) - (ai * wi + aj * wj).cross(normal);
    expectClose(block.arm_i[k], ai, "arm_i", k);
    const bool touch = block.has_contact[k] != 0.0 && overlap > 0.0;
    EXPECT_EQ(block.touching[k] != 0.0, touch) << k;
    if (touch)
    {
      ContactInput in{ normal, overlap, v_rel, block.radius_eff[k], block.mass_eff[k] };
      Vec3 history = history0[k];
      const ContactOutput out = hertzMindlinContact(hm, in, history, dt);
      const double force_scale = 1.0 + std::abs(out.normal_force_n);
      EXPECT_NEAR(block.contact_normal_force[k], out.normal_force_n, 1e-11 * force_scale) << k;
      const Vec3 ft(block.ftx[k], block.fty[k], block.ftz[k]);
      EXPECT_LT((ft - out.tangential_force_n).norm(), 1e-11 * force_scale) << k;
      EXPECT_LT((Vec3(block.hx[k], block.hy[k], block.hz[k]) - history).norm(), 1e-11 * (1.0 + history.norm())) << k;
      expectClose(block.rolling[k] * ai, rollingResistanceNm(hm.rolling_friction, out.elastic_normal_force_n, ai),
                  "rolling", k);
      EXPECT_NEAR(block.elastic_energy[k], out.elastic_energy_j, 1e-10 * (1.0 + out.elastic_energy_j)) << k;
      EXPECT_NEAR(block.damping_power[k], out.damping_power_w, 1e-10 * (1.0 + std::abs(out.damping_power_w))) << k;
      EXPECT_NEAR(block.friction_power[k], out.friction_power_w, 1e-10 * (1.0 + std::abs(out.friction_power_w))) << k;
      ++counts.touching;
      counts.sliding += out.sliding ? 1 : 0;
    }
    else
    {
      EXPECT_EQ(block.contact_normal_force[k], 0.0);
      EXPECT_EQ(block.hx[k], 0.0);
      ++counts.apart;
    }
    BondTrial t = trial0[k];
    const BondSection section = bondSection(std::sqrt(area[k] / 3.14159265358979323846));
    rotateBondTrial(t, frame0[k], normal);
    incrementBondTrial(t, section, s_n, s_t, normal, v_rel, wi - wj, dt);
    expectClose(nf[k], t.normal_force_n, "normal force", k);
    expectClose(tw[k], t.twist_moment_nm, "twist", k);
    expectClose(Vec3(sx[k], sy[k], sz[k]), t.shear_force_n, "shear force", k);
    expectClose(Vec3(bx[k], by[k], bz[k]), t.bending_moment_nm, "bending moment", k);
    expectClose(Vec3(ox[k], oy[k], oz[k]), normal, "frame", k);
    BondDamage state;
    state.max_separation_m = max_sep[k];
    state.damage = damage[k];
    const bool surely = bondStressSurelyAtMost(t, section, params.inverse_shear_factor_sq, compression_counts,
                                               bondDamageThresholdPa(state, s_n, strength[k]));
    EXPECT_EQ(block.needs_exact[k] != 0.0, !surely) << k;
    counts.exact += surely ? 0 : 1;
    const double intact = 1.0 - damage[k];
    expectClose(Vec3(block.fbx[k], block.fby[k], block.fbz[k]),
                intact * (t.shear_force_n - t.normal_force_n * normal), "bond force", k);
    expectClose(Vec3(block.mx[k], block.my[k], block.mz[k]),
                intact * (t.twist_moment_nm * normal + t.bending_moment_nm), "bond moment", k);
  }
  return counts;
}

TEST(PairBondKernel, MatchesTheScalarLawsLaneByLane)
{
  for (bool clamp : { false, true })
    for (bool compression : { true, false })
    {
      const Counts c = compareOnRandomBlock(clamp, compression, 11u + (clamp ? 1u : 0u) + (compression ? 2u : 0u));
      // Every branch was visited, or the comparison proves little.
      EXPECT_GT(c.apart, 10);
      EXPECT_GT(c.touching, 40);
      EXPECT_GT(c.sliding, 5);
      EXPECT_GT(c.exact, 5);
      EXPECT_LT(c.exact, static_cast<int>(kBondBlock) - 5);
    }
}
}  // namespace
}  // namespace ice_ridge_dem
