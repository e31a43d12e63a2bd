// The SIMD pair bond kernel against the scalar laws it vectorises (contact_law.h, bond_law.h):
// the same Hertz-Mindlin contact and the same bond increment, lane by lane, on random states
// that visit every branch (apart, touching, sliding, clamped, rotating frames, both switches).
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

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
  int apart = 0, touching = 0, sliding = 0, clamped = 0, exact = 0;
};

/// A block of random bonded pairs (with their contacts' state) and their bond columns, the
/// kernel's whole input.
struct RandomBonds
{
  HertzMindlinParams hm;
  BondParams bond;
  PairBondKernelParams params;
  PairBondBlock block;
  std::vector<double> nf, tw, sx, sy, sz, bx, by, bz, ox, oy, oz;
  std::vector<double> bond_radius, max_sep, damage, strength;
  std::vector<BondTrial> trial0;
  std::vector<Vec3> frame0, history0;
  PairBondColumns columns(std::size_t from)
  {
    // Field by field, by name: a column added to PairBondColumns cannot shift the others.
    PairBondColumns c{};
    c.normal_force = nf.data() + from, c.twist = tw.data() + from;
    c.shear_x = sx.data() + from, c.shear_y = sy.data() + from, c.shear_z = sz.data() + from;
    c.bend_x = bx.data() + from, c.bend_y = by.data() + from, c.bend_z = bz.data() + from;
    c.frame_x = ox.data() + from, c.frame_y = oy.data() + from, c.frame_z = oz.data() + from;
    c.bond_radius = bond_radius.data() + from;
    c.max_separation = max_sep.data() + from, c.damage = damage.data() + from, c.strength = strength.data() + from;
    return c;
  }
};

RandomBonds makeRandomBonds(bool clamp, bool compression_counts, unsigned seed)
{
  RandomBonds r;
  Material ice;
  HertzMindlinParams& hm = r.hm;
  hm = makeHertzMindlinParams(ice, ice, clamp);
  BondParams& bond = r.bond;
  bond.strength_pa = 2e4;
  bond.shear_factor = 0.7;
  bond.compression_counts = compression_counts;
  const double s_n = bond.normal_stiffness_npm3, s_t = bond.shear_factor * s_n, dt = 1.5e-4;
  r.params = PairBondKernelParams{ hm, s_n, s_t, 1.0 / (bond.shear_factor * bond.shear_factor), compression_counts,
                                   dt, kBondBoundMargin };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&](double scale) { return Vec3(scale * u(rng), scale * u(rng), scale * u(rng)); };

  constexpr std::size_t n = kBondBlock;
  PairBondBlock& block = r.block;
  for (std::vector<double>* column : { &r.nf, &r.tw, &r.sx, &r.sy, &r.sz, &r.bx, &r.by, &r.bz, &r.ox, &r.oy, &r.oz,
                                       &r.bond_radius, &r.max_sep, &r.damage, &r.strength })
    column->assign(n, 0.0);
  r.trial0.resize(n);
  r.frame0.resize(n);
  r.history0.resize(n);
  auto &nf = r.nf, &tw = r.tw, &sx = r.sx, &sy = r.sy, &sz = r.sz, &bx = r.bx, &by = r.by, &bz = r.bz;
  auto &ox = r.ox, &oy = r.oy, &oz = r.oz, &bond_radius = r.bond_radius;
  auto &max_sep = r.max_sep, &damage = r.damage, &strength = r.strength;
  auto &trial0 = r.trial0;
  auto &frame0 = r.frame0, &history0 = r.history0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const double ri = 0.25 + 0.2 * std::abs(u(rng)), rj = 0.25 + 0.2 * std::abs(u(rng));
    const Vec3 dir = vec(1.0).normalized();
    // A fifth apart, one in eight barely touching and separating fast (the clamp's case).
    const bool barely = k % 8 == 1;
    const double gap = k % 5 == 0 ? 1e-3 * std::abs(u(rng)) : barely ? -1e-6 : -2e-3 * std::abs(u(rng));
    const Vec3 d = (ri + rj + gap) * dir;
    block.dx[k] = d.x(), block.dy[k] = d.y(), block.dz[k] = d.z();
    block.radius_i[k] = ri, block.radius_j[k] = rj;
    const Vec3 dv = barely ? Vec3(0.1 * dir + vec(0.01)) : vec(k % 3 == 0 ? 2.0 : 0.02);
    const Vec3 wi = vec(0.5), wj = vec(0.5);
    block.dvx[k] = dv.x(), block.dvy[k] = dv.y(), block.dvz[k] = dv.z();
    block.wix[k] = wi.x(), block.wiy[k] = wi.y(), block.wiz[k] = wi.z();
    block.wjx[k] = wj.x(), block.wjy[k] = wj.y(), block.wjz[k] = wj.z();
    block.has_contact[k] = k % 7 == 0 ? 0.0 : 1.0;  // some lanes two kinematic bodies: no contact
    block.radius_eff[k] = effectiveRadiusM(ri, rj);
    block.mass_eff[k] = pairMassEffKg(1.0 / (920.0 * 4.18879 * ri * ri * ri), 1.0 / (920.0 * 4.18879 * rj * rj * rj));
    // Histories tangent to the stored frame (a step old), so that the rotation into the new
    // tangent plane matters; some large enough to slide, some zero (a fresh touch). (History
    // along the new normal would be a quarter turn in one step; its rescaled round-off has no
    // defined direction, in the scalar law as in the kernel.)
    frame0[k] = k % 6 == 0 ? dir : Vec3(dir + vec(3e-2)).normalized();  // some frames unchanged
    const Vec3 h = vec(k % 4 == 0 ? 1e-2 : 1e-5);
    history0[k] = k % 11 == 3 ? Vec3::Zero() : Vec3(h - h.dot(frame0[k]) * frame0[k]);
    if (gap > 0.0 || block.has_contact[k] == 0.0)
      history0[k].setZero();  // apart, or no contact: no history
    block.hx[k] = history0[k].x(), block.hy[k] = history0[k].y(), block.hz[k] = history0[k].z();
    block.touching[k] = gap > 0.0 || block.has_contact[k] == 0.0 ? 0.0 : 1.0;
    bond_radius[k] = 0.5 * std::min(ri, rj);
    BondTrial t;
    t.normal_force_n = 3e3 * u(rng);
    t.shear_force_n = vec(2e3);
    t.twist_moment_nm = 3e2 * u(rng);
    t.bending_moment_nm = vec(3e2);
    trial0[k] = t;
    nf[k] = t.normal_force_n, tw[k] = t.twist_moment_nm;
    sx[k] = t.shear_force_n.x(), sy[k] = t.shear_force_n.y(), sz[k] = t.shear_force_n.z();
    bx[k] = t.bending_moment_nm.x(), by[k] = t.bending_moment_nm.y(), bz[k] = t.bending_moment_nm.z();
    ox[k] = frame0[k].x(), oy[k] = frame0[k].y(), oz[k] = frame0[k].z();
    strength[k] = k % 3 == 0 ? bond.strength_pa : 100.0 * bond.strength_pa;  // weak ones need the exact stress
    max_sep[k] = k % 2 == 0 ? 0.0 : strength[k] / s_n + 5e-6;
    damage[k] = k % 2 == 0 ? 0.0 : 0.2;
  }
  return r;
}

Counts compareOnRandomBlock(bool clamp, bool compression_counts, unsigned seed)
{
  RandomBonds r = makeRandomBonds(clamp, compression_counts, seed);
  constexpr std::size_t n = kBondBlock;
  const HertzMindlinParams& hm = r.hm;
  const PairBondKernelParams& params = r.params;
  const double s_n = params.bond_normal_stiffness_npm3, s_t = params.bond_shear_stiffness_npm3;
  const double dt = params.increment_dt_s;
  PairBondBlock& block = r.block;
  auto &nf = r.nf, &tw = r.tw, &sx = r.sx, &sy = r.sy, &sz = r.sz, &bx = r.bx, &by = r.by, &bz = r.bz;
  auto &ox = r.ox, &oy = r.oy, &oz = r.oz, &bond_radius = r.bond_radius, &max_sep = r.max_sep, &damage = r.damage;
  auto &strength = r.strength;
  auto &trial0 = r.trial0;
  auto &frame0 = r.frame0, &history0 = r.history0;
  pairBondKernel(params, block, r.columns(0), n);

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
      counts.clamped += clamp && out.normal_force_n == 0.0 ? 1 : 0;
    }
    else
    {
      EXPECT_EQ(block.contact_normal_force[k], 0.0);
      EXPECT_EQ(block.hx[k], 0.0);
      ++counts.apart;
    }
    BondTrial t = trial0[k];
    const BondSection section = bondSection(bond_radius[k]);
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
    // The pair's loads from the contact and bond parts: (-arm n) x F on each side, the moment on
    // i and reversed on j.
    const Vec3 ft(block.ftx[k], block.fty[k], block.ftz[k]), fb(block.fbx[k], block.fby[k], block.fbz[k]);
    const Vec3 moment(block.mx[k], block.my[k], block.mz[k]);
    const Vec3 force = block.contact_normal_force[k] * normal + ft + fb;
    const double scale = 1.0 + force.norm() + moment.norm();
    EXPECT_LT((Vec3(block.fx[k], block.fy[k], block.fz[k]) - force).norm(), 1e-11 * scale) << k;
    EXPECT_LT((Vec3(block.tix[k], block.tiy[k], block.tiz[k]) - ((-ai * normal).cross(ft + fb) + moment)).norm(),
              1e-11 * scale)
        << k;
    EXPECT_LT((Vec3(block.tjx[k], block.tjy[k], block.tjz[k]) - ((-aj * normal).cross(ft + fb) - moment)).norm(),
              1e-11 * scale)
        << k;
    expectClose(block.rolling_i[k], block.rolling[k] * ai, "rolling_i", k);
    expectClose(block.rolling_j[k], block.rolling[k] * aj, "rolling_j", k);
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
      if (clamp)
      {
        EXPECT_GT(c.clamped, 5);
      }
      EXPECT_GT(c.exact, 5);
      EXPECT_LT(c.exact, static_cast<int>(kBondBlock) - 5);
    }
}
using Column = double (PairBondBlock::*)[kBondBlock];
const Column kBlockInputs[] = { &PairBondBlock::dx, &PairBondBlock::dy, &PairBondBlock::dz, &PairBondBlock::radius_i,
                                &PairBondBlock::radius_j, &PairBondBlock::dvx, &PairBondBlock::dvy, &PairBondBlock::dvz,
                                &PairBondBlock::wix, &PairBondBlock::wiy, &PairBondBlock::wiz, &PairBondBlock::wjx,
                                &PairBondBlock::wjy, &PairBondBlock::wjz, &PairBondBlock::has_contact,
                                &PairBondBlock::radius_eff, &PairBondBlock::mass_eff, &PairBondBlock::hx,
                                &PairBondBlock::hy, &PairBondBlock::hz };
const Column kBlockOutputs[] = { &PairBondBlock::contact_normal_force, &PairBondBlock::ftx,
                                 &PairBondBlock::fty, &PairBondBlock::ftz, &PairBondBlock::rolling,
                                 &PairBondBlock::elastic_energy, &PairBondBlock::damping_power,
                                 &PairBondBlock::friction_power, &PairBondBlock::arm_i, &PairBondBlock::arm_j,
                                 &PairBondBlock::fbx, &PairBondBlock::fby, &PairBondBlock::fbz, &PairBondBlock::mx,
                                 &PairBondBlock::my, &PairBondBlock::mz, &PairBondBlock::needs_exact,
                                 &PairBondBlock::fx, &PairBondBlock::fy, &PairBondBlock::fz, &PairBondBlock::tix,
                                 &PairBondBlock::tiy, &PairBondBlock::tiz, &PairBondBlock::tjx, &PairBondBlock::tjy,
                                 &PairBondBlock::tjz, &PairBondBlock::rolling_i, &PairBondBlock::rolling_j,
                                 &PairBondBlock::hx, &PairBondBlock::hy, &PairBondBlock::hz, &PairBondBlock::touching };

TEST(PairBondKernel, ALaneGivesTheSameBitsWhereverItSits)
{
  // Chunk 1 starts at any bond, so a bond's lane and its columns' alignment vary with the
  // state: every lane must round the same in the vector body, the peeled and the tail loop.
  RandomBonds full = makeRandomBonds(true, true, 5u);
  RandomBonds part = full;
  pairBondKernel(full.params, full.block, full.columns(0), kBondBlock);
  for (std::size_t offset : { 1u, 3u, 7u, 13u })
  {
    RandomBonds shifted = part;
    const std::size_t count = 37;
    PairBondBlock moved;
    for (Column column : kBlockInputs)
      for (std::size_t q = 0; q < count; ++q)
        (moved.*column)[q] = (part.block.*column)[offset + q];
    pairBondKernel(shifted.params, moved, shifted.columns(offset), count);
    for (std::size_t q = 0; q < count; ++q)
    {
      for (Column column : kBlockOutputs)
        EXPECT_EQ((moved.*column)[q], (full.block.*column)[offset + q]) << "lane " << offset + q;
      const std::size_t k = offset + q;
      EXPECT_EQ(shifted.nf[k], full.nf[k]);
      EXPECT_EQ(shifted.sx[k], full.sx[k]);
      EXPECT_EQ(shifted.bz[k], full.bz[k]);
      EXPECT_EQ(shifted.tw[k], full.tw[k]);
      EXPECT_EQ(shifted.oy[k], full.oy[k]);
    }
    EXPECT_EQ(shifted.nf[offset + count], part.nf[offset + count]);  // nothing past the count
  }
}

TEST(PairBondKernel, CombiningALaneAgainGivesTheKernelsBits)
{
  // The exact damage path forms a lane's pair loads again with combinePairLoads: with unchanged
  // bond loads it must give the kernel's own bits, and with zero bond loads (a broken bond) the
  // contact alone.
  RandomBonds r = makeRandomBonds(false, true, 3u);
  pairBondKernel(r.params, r.block, r.columns(0), kBondBlock);
  const PairBondBlock kernel = r.block;
  int touching = 0;
  for (std::size_t q = 0; q < kBondBlock; ++q)
  {
    const Column pair_loads[] = { &PairBondBlock::fx,  &PairBondBlock::fy,  &PairBondBlock::fz,
                                  &PairBondBlock::tix, &PairBondBlock::tiy, &PairBondBlock::tiz,
                                  &PairBondBlock::tjx, &PairBondBlock::tjy, &PairBondBlock::tjz,
                                  &PairBondBlock::rolling_i, &PairBondBlock::rolling_j };
    for (Column column : pair_loads)
      (r.block.*column)[q] = -1.0;
    combinePairLoads(r.block, q, r.ox[q], r.oy[q], r.oz[q]);
    for (Column column : pair_loads)
      EXPECT_EQ((r.block.*column)[q], (kernel.*column)[q]) << "lane " << q;

    r.block.fbx[q] = r.block.fby[q] = r.block.fbz[q] = r.block.mx[q] = r.block.my[q] = r.block.mz[q] = 0.0;
    combinePairLoads(r.block, q, r.ox[q], r.oy[q], r.oz[q]);
    const Vec3 n(r.ox[q], r.oy[q], r.oz[q]), ft(kernel.ftx[q], kernel.fty[q], kernel.ftz[q]);
    const Vec3 contact_force = kernel.contact_normal_force[q] * n + ft;
    EXPECT_EQ(Vec3(r.block.fx[q], r.block.fy[q], r.block.fz[q]), contact_force) << "lane " << q;
    EXPECT_EQ(Vec3(r.block.tix[q], r.block.tiy[q], r.block.tiz[q]), kernel.arm_i[q] * ft.cross(n)) << "lane " << q;
    touching += r.block.touching[q] != 0.0 ? 1 : 0;
  }
  EXPECT_GT(touching, 10);  // the contact-only case was really exercised
}

TEST(PairBondKernel, TheFirstEvaluationOnlyRotates)
{
  // increment_dt = 0 (the t = 0 evaluation): the trial loads keep their size, scalars stay.
  RandomBonds r = makeRandomBonds(false, true, 9u);
  r.params.increment_dt_s = 0.0;
  const RandomBonds before = r;
  pairBondKernel(r.params, r.block, r.columns(0), kBondBlock);
  for (std::size_t k = 0; k < kBondBlock; ++k)
  {
    EXPECT_EQ(r.nf[k], before.nf[k]);
    EXPECT_EQ(r.tw[k], before.tw[k]);
    const double shear0 = before.trial0[k].shear_force_n.norm();
    EXPECT_NEAR(Vec3(r.sx[k], r.sy[k], r.sz[k]).norm(), shear0, 1e-12 * shear0);
  }
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem
{
namespace
{
TEST(PairContactKernel, MatchesTheScalarContactLawBitForBit)
{
  // Random touching pairs, some sliding, some with a fresh history: the contact kernel must give
  // the scalar law's loads (hertzMindlinContact, F = F_N n + F_t, torques arm F_t x n) to the last
  // bit, as the contact loop's scalar path gave them before the kernel.
  for (bool clamp : { false, true })
  {
    Material ice;
    const HertzMindlinParams hm = makeHertzMindlinParams(ice, ice, clamp);
    const double dt = 1.5e-4;
    const PairBondKernelParams params{ hm, 0.0, 0.0, 0.0, true, dt, kBondBoundMargin };
    std::mt19937 rng(clamp ? 21u : 20u);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto vec = [&](double scale) { return Vec3(scale * u(rng), scale * u(rng), scale * u(rng)); };
    PairContactBlock block;
    std::vector<Vec3> history0(kBondBlock);
    for (std::size_t k = 0; k < kBondBlock; ++k)
    {
      const double ri = 0.25 + 0.2 * std::abs(u(rng)), rj = 0.25 + 0.2 * std::abs(u(rng));
      const Vec3 dir = vec(1.0).normalized();
      // One in eight barely touching and separating fast (the clamp's case).
      const bool barely = k % 8 == 1;
      const Vec3 d = (ri + rj - (barely ? 1e-7 : 2e-3 * std::abs(u(rng)) + 1e-7)) * dir;
      const Vec3 dv = barely ? Vec3(0.1 * dir) : vec(k % 3 == 0 ? 2.0 : 0.02);
      const Vec3 wi = vec(0.5), wj = vec(0.5);
      block.dx[k] = d.x(), block.dy[k] = d.y(), block.dz[k] = d.z();
      block.radius_i[k] = ri, block.radius_j[k] = rj;
      block.dvx[k] = dv.x(), block.dvy[k] = dv.y(), block.dvz[k] = dv.z();
      block.wix[k] = wi.x(), block.wiy[k] = wi.y(), block.wiz[k] = wi.z();
      block.wjx[k] = wj.x(), block.wjy[k] = wj.y(), block.wjz[k] = wj.z();
      block.radius_eff[k] = effectiveRadiusM(ri, rj);
      block.mass_eff[k] = pairMassEffKg(1.0 / (920.0 * 4.18879 * ri * ri * ri), 1.0 / (920.0 * 4.18879 * rj * rj * rj));
      const Vec3 h = vec(k % 4 == 0 ? 1e-2 : 1e-5);
      history0[k] = k % 11 == 3 ? Vec3::Zero() : Vec3(h - 0.5 * h.dot(dir) * dir);
      block.hx[k] = history0[k].x(), block.hy[k] = history0[k].y(), block.hz[k] = history0[k].z();
    }
    pairContactKernel(params, block, kBondBlock);
    int sliding = 0, clamped = 0;
    for (std::size_t k = 0; k < kBondBlock; ++k)
    {
      // The scalar path: the contact point's kinematics, hertzMindlinContact, the pair's loads.
      const Vec3 d(block.dx[k], block.dy[k], block.dz[k]);
      const double dist = std::sqrt(d.squaredNorm());
      const Vec3 n = d * (1.0 / dist);
      const double overlap = block.radius_i[k] + block.radius_j[k] - dist;
      const double ai = block.radius_i[k] - 0.5 * overlap, aj = block.radius_j[k] - 0.5 * overlap;
      const Vec3 wi(block.wix[k], block.wiy[k], block.wiz[k]), wj(block.wjx[k], block.wjy[k], block.wjz[k]);
      const Vec3 v = Vec3(block.dvx[k], block.dvy[k], block.dvz[k]) - (ai * wi + aj * wj).cross(n);
      Vec3 history = history0[k];
      const ContactOutput out =
          hertzMindlinContact(hm, ContactInput{ n, overlap, v, block.radius_eff[k], block.mass_eff[k] }, history, dt);
      const Vec3 force = out.normal_force_n * n + out.tangential_force_n;
      const Vec3 torque_per_arm = out.tangential_force_n.cross(n);
      EXPECT_EQ(Vec3(block.fx[k], block.fy[k], block.fz[k]), force) << "lane " << k;
      EXPECT_EQ(Vec3(block.tix[k], block.tiy[k], block.tiz[k]), ai * torque_per_arm) << "lane " << k;
      EXPECT_EQ(Vec3(block.tjx[k], block.tjy[k], block.tjz[k]), aj * torque_per_arm) << "lane " << k;
      EXPECT_EQ(Vec3(block.hx[k], block.hy[k], block.hz[k]), history) << "lane " << k;
      EXPECT_EQ(block.rolling_i[k], rollingResistanceNm(hm.rolling_friction, out.elastic_normal_force_n, ai));
      EXPECT_EQ(block.rolling_j[k], rollingResistanceNm(hm.rolling_friction, out.elastic_normal_force_n, aj));
      EXPECT_EQ(block.elastic_energy[k], out.elastic_energy_j) << "lane " << k;
      EXPECT_EQ(block.damping_power[k], out.damping_power_w) << "lane " << k;
      EXPECT_EQ(block.friction_power[k], out.friction_power_w) << "lane " << k;
      sliding += out.sliding ? 1 : 0;
      clamped += out.normal_force_n == 0.0 ? 1 : 0;
    }
    EXPECT_GT(sliding, 5);  // the Coulomb branch was visited
    if (clamp)
    {
      EXPECT_GT(clamped, 2);  // and the clamp
    }
  }
}

/// The instructions of one function of the engine library, as objdump (binutils) prints them.
std::string disassembly(const std::string& function)
{
  const std::string command = std::string("objdump -d --no-show-raw-insn -C '") + RIDGE_ENGINE_LIBRARY + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe)
    return "";
  // "<ice_ridge_dem::f(" or, for a template, "<void ice_ridge_dem::f<...>("
  const std::string head = "ice_ridge_dem::" + function + "(";
  std::string body, line;
  bool inside = false;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe.get()))
  {
    line = buffer;
    if (!inside)  // the function's own label, not its PLT stub ("...)@plt>:")
      inside = line.find('<') != std::string::npos && line.find(head) != std::string::npos &&
               line.find(")>:") != std::string::npos;
    else if (line == "\n")
      break;
    else
      body += line;
  }
  return body;
}

int occurrences(const std::string& text, const std::string& word)
{
  int n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
    ++n;
  return n;
}

// R* and m* formed on the lanes are the closed forms, R* = R_i R_j / (R_i + R_j) and
// m* = m_i m_j / (m_i + m_j) (a kinematic partner, inverse mass 0, leaves m* = m_i), and to the bit
// what the scalar laws give, in both kinds of block and at any count; lanes beyond the count are
// left alone.
template <typename Block>
void expectLanesFormTheirConstants(std::size_t count)
{
  auto block = std::make_unique<Block>();
  std::mt19937 rng(static_cast<unsigned>(count));
  std::uniform_real_distribution<double> radius(0.2275, 0.4725), mass(100.0, 500.0);
  std::vector<double> m_i(kBondBlock), m_j(kBondBlock);
  for (std::size_t q = 0; q < kBondBlock; ++q)
  {
    block->radius_i[q] = radius(rng), block->radius_j[q] = radius(rng);
    m_i[q] = mass(rng), m_j[q] = mass(rng);
    block->inv_mass_i[q] = 1.0 / m_i[q];
    block->inv_mass_j[q] = q % 5 == 2 ? 0.0 : 1.0 / m_j[q];  // every fifth partner kinematic
    block->radius_eff[q] = block->mass_eff[q] = -7.0;
  }
  formPairConstants(*block, count);
  for (std::size_t q = 0; q < kBondBlock; ++q)
  {
    if (q >= count)
    {
      EXPECT_EQ(block->radius_eff[q], -7.0) << "lane " << q << " beyond " << count;
      EXPECT_EQ(block->mass_eff[q], -7.0) << "lane " << q << " beyond " << count;
      continue;
    }
    const double r_i = block->radius_i[q], r_j = block->radius_j[q];
    EXPECT_EQ(block->radius_eff[q], effectiveRadiusM(r_i, r_j)) << "lane " << q;
    EXPECT_EQ(block->mass_eff[q], pairMassEffKg(block->inv_mass_i[q], block->inv_mass_j[q])) << "lane " << q;
    EXPECT_NEAR(block->radius_eff[q], r_i * r_j / (r_i + r_j), 1e-15) << "lane " << q;
    const double m_star = block->inv_mass_j[q] == 0.0 ? m_i[q] : m_i[q] * m_j[q] / (m_i[q] + m_j[q]);
    EXPECT_NEAR(block->mass_eff[q], m_star, 1e-12 * m_star) << "lane " << q;
  }
}

TEST(PairBondKernel, FormsREffAndMEffOfEachLaneInClosedForm)
{
  for (std::size_t count : { std::size_t{ 2 }, std::size_t{ 37 }, kBondBlock })
  {
    expectLanesFormTheirConstants<PairContactBlock>(count);
    expectLanesFormTheirConstants<PairBondBlock>(count);
  }
}

TEST(PairBondKernel, EveryLaneLoopIsVectorised)
{
#if !defined(__x86_64__)
  GTEST_SKIP() << "the instruction names checked are x86-64's";
#endif
#if !defined(RIDGE_NATIVE_KERNEL)
  GTEST_SKIP() << "built with RIDGE_NATIVE_KERNEL off: for plain SSE2 the compiler keeps the lanes scalar";
#endif
  // A branch in a lane (&& instead of &) once stopped the bond kernel vectorising: the same bits,
  // twice the time, and nothing but the instructions to show it. A vectorised loop does its
  // multiplies on packed doubles (mulpd at any width; its scalar remainder adds as many mulsd),
  // an unvectorised one on scalars only. The body-load pass's lanes (step_integration.cpp) as the
  // packing and the punch run them: with water and drag, with water only; both with the kick.
  for (const char* function : { "pairBondKernel", "pairContactKernel",
                                "(anonymous namespace)::bodyLoadLanes<true, true, true>",
                                "(anonymous namespace)::bodyLoadLanes<true, false, true>" })
  {
    const std::string code = disassembly(function);
    ASSERT_GT(code.size(), 1000u) << function << " not found in " << RIDGE_ENGINE_LIBRARY << " by objdump";
    const int packed = occurrences(code, "mulpd"), scalar = occurrences(code, "mulsd");
    EXPECT_GE(2 * packed, scalar) << function << ": " << packed << " packed and " << scalar
                                  << " scalar double multiplies: the loop no longer vectorises";
  }
}
}  // namespace
}  // namespace ice_ridge_dem
