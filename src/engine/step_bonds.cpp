// Stage "bond forces": the freeze bonds of particle pairs (SIMD kernel) and of particles to
// geometry, per chunk; and the stage "broken bonds", which removes the bonds that failed.
#include <algorithm>

#include "ice_ridge_dem/engine/pair_bond_kernel.h"
#include "ice_ridge_dem/engine/world.h"
#include "step_loads.h"

namespace ice_ridge_dem
{
using step::addLaneEnergy;
using step::addLaneLoadsOnI;
using step::addLaneLoadsOnJ;
using step::BondConstants;
using step::setLane;

namespace
{
/// Loads one bond transmits to particle i after this step's update.
struct BondLoads
{
  Vec3 force_n = Vec3::Zero();   ///< on i, at the bond centre
  Vec3 moment_nm = Vec3::Zero(); ///< pure moment on i (twist and bending)
  double dissipated_j = 0.0;     ///< released by this step's damage (all that was left on failure)
  bool broken = false;
};

/// The end of the bond pipeline once the trial loads have their increment: the effective stress
/// and cohesive damage, then the damaged loads the bond transmits along `normal`. The exact stress
/// (three square roots) is evaluated only when the cheap bound cannot rule out damage.
inline BondLoads finishBond(BondTable& table, std::size_t k, const BondConstants& bc, const BondTrial& trial,
                            const Vec3& normal)
{
  BondLoads out;
  const BondSection section = table.section(k);
  const BondParams& params = bc.params;
  const double threshold = bondDamageThresholdPa(table.damageState(k), bc.s_n, table.strength_pa[k]);
  if (!bondStressSurelyAtMost(trial, section, bc.inverse_shear_factor_sq, params.compression_counts, threshold))
  {
    const double stress = bondEffectiveStressPa(trial, section, params.shear_factor, params.compression_counts);
    const BondDamage before = table.damageState(k);
    const BondDamage after =
        updateBondDamage(before, stress, bc.s_n, table.strength_pa[k], params.dissipation_distance_m);
    table.setDamageState(k, after);
    // Secant damage at fixed deformation releases (D_new - D_old) of the undamaged energy.
    if (after.damage != before.damage)
      out.dissipated_j = (after.damage - before.damage) * bondElasticEnergyJ(trial, section, bc.s_n, bc.s_t, 0.0);
    if (after.state == BondStatus::Broken)
    {
      out.broken = true;
      return out;
    }
  }
  const TransmittedBondLoads<double> transmitted =
      transmittedBondLoads(bondLoadsOf(trial), componentsOf(normal), table.damage[k]);
  out.force_n = Vec3(transmitted.force_n.x, transmitted.force_n.y, transmitted.force_n.z);
  out.moment_nm = Vec3(transmitted.moment_nm.x, transmitted.moment_nm.y, transmitted.moment_nm.z);
  return out;
}

/// The whole bond pipeline of one bond (the scalar path, for geometry bonds): rotate the stored
/// loads with the contact, add this step's increment, then finishBond.
inline BondLoads updateBond(BondTable& table, std::size_t k, const BondConstants& bc, const Vec3& normal,
                            const Vec3& relative_velocity_mps, const Vec3& relative_angular_velocity_radps,
                            double increment_dt)
{
  BondTrial trial = table.trial(k);
  rotateBondTrial(trial, table.frameNormal(k), normal);
  table.setFrameNormal(k, normal);
  incrementBondTrial(trial, table.section(k), bc.s_n, bc.s_t, normal, relative_velocity_mps,
                     relative_angular_velocity_radps, increment_dt);
  table.setTrial(k, trial);
  return finishBond(table, k, bc, trial, normal);
}

/// The bond table's columns from bond `start` on.
PairBondColumns bondColumns(BondTable& b, std::size_t start)
{
  // Field by field, by name: a column added to PairBondColumns cannot shift the others.
  PairBondColumns c{};
  c.normal_force = b.normal_force_n.data() + start, c.twist = b.twist_moment_nm.data() + start;
  c.shear_x = b.shear_force_x_n.data() + start, c.shear_y = b.shear_force_y_n.data() + start;
  c.shear_z = b.shear_force_z_n.data() + start;
  c.bend_x = b.bending_moment_x_nm.data() + start, c.bend_y = b.bending_moment_y_nm.data() + start;
  c.bend_z = b.bending_moment_z_nm.data() + start;
  c.frame_x = b.normal_x.data() + start, c.frame_y = b.normal_y.data() + start, c.frame_z = b.normal_z.data() + start;
  c.bond_radius = b.radius_m.data() + start;
  c.max_separation = b.max_separation_m.data() + start, c.damage = b.damage.data() + start;
  c.strength = b.strength_pa.data() + start;
  return c;
}

/// How many bonds ahead the bond loop prefetches (about five particles' bonds).
constexpr std::size_t kBondPrefetchDistance = 16;

/// Lane q's contact state from its candidate row: the tangential history (zero where the pair
/// does not touch); the kernel gives the touching flag.
inline void gatherContact(PairBondBlock& block, std::size_t q, const Vec3& history_m)
{
  block.has_contact[q] = 1.0;
  block.hx[q] = history_m.x(), block.hy[q] = history_m.y(), block.hz[q] = history_m.z();
}

/// Lane q of a bond without a candidate: no contact this step (m* and, for a wall, R* any
/// positive number: the kernel's law gives zero where it does not touch).
inline void gatherNoContact(PairBondBlock& block, std::size_t q)
{
  block.has_contact[q] = 0.0;
  block.inv_mass_i[q] = block.inv_mass_j[q] = 0.5;
  block.radius_eff[q] = block.mass_eff[q] = 1.0;
  block.hx[q] = block.hy[q] = block.hz[q] = 0.0;
}

/// The block's contact states back to their candidate rows (`row`[q], none for -1), in a loop of
/// their own: a byte store may alias anything, and among the loads' scatter it would make every
/// column's address be read again. The chunks of the bonds and of the candidates are cut at the
/// same particles (step_interactions.cpp), so a bond and its row are in one chunk and one thread
/// writes both; the contact loops leave bonded rows alone.
template <typename Contacts>
void scatterContacts(const PairBondBlock& block, const int* row, std::size_t count, Contacts& contacts)
{
  std::uint8_t* const touching = contacts.touching.data();
  Vec3* const history = contacts.tangential_history_m.data();
  for (std::size_t q = 0; q < count; ++q)
    if (const int r = row[q]; r >= 0)
    {
      touching[r] = block.touching[q] != 0.0 ? 1 : 0;
      history[r] = Vec3(block.hx[q], block.hy[q], block.hz[q]);
    }
}

bool sameContactLaw(const HertzMindlinParams& a, const HertzMindlinParams& b)
{
  return a.youngs_modulus_eff_pa == b.youngs_modulus_eff_pa && a.shear_modulus_eff_pa == b.shear_modulus_eff_pa &&
         a.damping_factor == b.damping_factor && a.friction == b.friction &&
         a.rolling_friction == b.rolling_friction && a.clamp_normal_force == b.clamp_normal_force &&
         a.tangential_damping_ratio == b.tangential_damping_ratio;
}

/// Lane q after the kernel, where the bound asked for the exact stress: the damage update, and
/// the lane's bond loads and pair loads formed again from the damaged (or, broken, zero) bond.
inline void finishLaneExactly(PairBondBlock& block, std::size_t q, BondTable& b, std::size_t k,
                              const BondConstants& bc, double& dissipated_j, std::size_t& broken)
{
  const Vec3 n = b.frameNormal(k);
  const BondLoads loads = finishBond(b, k, bc, b.trial(k), n);
  dissipated_j += loads.dissipated_j;
  broken += loads.broken ? 1 : 0;
  block.fbx[q] = loads.force_n.x(), block.fby[q] = loads.force_n.y(), block.fbz[q] = loads.force_n.z();
  block.mx[q] = loads.moment_nm.x(), block.my[q] = loads.moment_nm.y(), block.mz[q] = loads.moment_nm.z();
  combinePairLoads(block, q, n.x(), n.y(), n.z());
}

}  // namespace

// Particle pairs hold most bonds, so their loop runs the SIMD kernel (pair_bond_kernel.h) in
// blocks: gather the pairs' state, the kernel, then each bond finished and scattered in order. In
// a bed beyond the caches the gather prefetches the partner's position, velocity, spin, force and
// torque a few bonds ahead, as the contact loop does, so that the scatter after the kernel finds
// the loads too.
void World::addPairBonds(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = pair_bonds_;
  PairContacts& candidates = contacts_.pairs;
  const BondConstants constants(bond_params_);
  const PairBondKernelParams kernel = step::kernelParams(pair_params_, constants, increment_dt);
  PairBondBlock& block = out.scratch.bond_block;
  // Chunk sums in locals, written once at the end.
  double dissipated_j = 0.0;
  std::size_t broken = 0;
  ContactSums sums;
  step::RunningLoads on_i;
  const bool prefetch = p.size() >= step::kPrefetchPartnersFromParticles;
  for (std::size_t start = begin; start < end; start += kBondBlock)
  {
    const std::size_t count = std::min(kBondBlock, end - start);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = start + q;
      if (prefetch && k + kBondPrefetchDistance < end)
      {
        const int ahead = b.j[k + kBondPrefetchDistance];
        __builtin_prefetch(p.x_m.data() + ahead);
        __builtin_prefetch(p.v_mps.data() + ahead);
        __builtin_prefetch(p.omega_radps.data() + ahead);
        __builtin_prefetch(out.force_n + ahead, 1);
        __builtin_prefetch(out.torque_nm + ahead, 1);
      }
      const int i = b.i[k], j = b.j[k];
      const Vec3 d = p.x_m[i] - p.x_m[j], dv = p.v_mps[i] - p.v_mps[j];
      setLane(block, q, d, p.radius_m[i], p.radius_m[j], dv, p.omega_radps[i], p.omega_radps[j]);
      if (const int c = b.contact[k]; c >= 0)
      {
        gatherContact(block, q, candidates.tangential_history_m[c]);
        block.inv_mass_i[q] = p.inv_mass_per_kg[i], block.inv_mass_j[q] = p.inv_mass_per_kg[j];
      }
      else
        gatherNoContact(block, q);
    }
    formPairConstants(block, count);
    pairBondKernel(kernel, block, bondColumns(b, start), count);
    scatterContacts(block, b.contact.data() + start, count, candidates);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = start + q;
      if (block.needs_exact[q] != 0.0)
        finishLaneExactly(block, q, b, k, constants, dissipated_j, broken);
      addLaneEnergy(block, q, sums);
      if (b.i[k] != on_i.particle)
        on_i.flushInto(out, b.i[k]);
      on_i.add(block, q);
      addLaneLoadsOnJ(out, static_cast<std::size_t>(b.j[k]), block, q);
    }
  }
  on_i.flushInto(out, -1);
  out.sums.contact += sums;
  out.sums.bond_dissipated_j += dissipated_j;
  out.sums.bonds_broken += broken;
}

// Geometry bonds run the pair kernel too, with the wall as a partner of radius 0 at the centre's
// distance along the wall normal: runs of bonds with one contact law (one wall material) and the
// particle centre outside the wall. A centre inside the solid or within a micrometre of its surface
// (a wrecked run) takes the scalar path.
void World::addWallBonds(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = wall_bonds_;
  WallContacts& candidates = contacts_.walls;
  const BondConstants constants(bond_params_);
  PairBondBlock& block = out.scratch.bond_block;
  // Chunk sums in locals, written once at the end.
  double dissipated_j = 0.0;
  std::size_t broken = 0;
  ContactSums sums;
  const auto wall_reference = [&](int w) { return Vec3(walls_[w].point_m + wall_offset_m_[w]); };
  for (std::size_t start = begin; start < end;)
  {
    const HertzMindlinParams& law = wall_params_[b.j[start]];
    std::size_t count = 0;
    for (; count < kBondBlock && start + count < end; ++count)
    {
      const std::size_t k = start + count;
      const int i = b.i[k], w = b.j[k];
      if (!sameContactLaw(wall_params_[w], law))
        break;
      const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
      if (!(prox.distance_m > 1e-6 * p.radius_m[i]))
        break;  // the centre at or inside the surface: the normal is not |d|'s to give
      const Vec3 d = prox.distance_m * prox.normal, dv = p.v_mps[i] - wall_velocity_mps_[w];
      setLane(block, count, d, p.radius_m[i], 0.0, dv, p.omega_radps[i], Vec3::Zero());
      if (const int c = b.contact[k]; c >= 0)
      {
        gatherContact(block, count, candidates.tangential_history_m[c]);
        // R* = R_i and m* = m_i, as the wall contact loop has them
        block.radius_eff[count] = p.radius_m[i], block.mass_eff[count] = p.mass_kg[i];
      }
      else
        gatherNoContact(block, count);
    }
    if (count == 0)
    {
      addWallBondScalar(start, out, increment_dt);
      ++start;
      continue;
    }
    pairBondKernel(step::kernelParams(law, constants, increment_dt), block, bondColumns(b, start), count);
    scatterContacts(block, b.contact.data() + start, count, candidates);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = start + q;
      const int i = b.i[k], w = b.j[k];
      if (block.needs_exact[q] != 0.0)
        finishLaneExactly(block, q, b, k, constants, dissipated_j, broken);
      addLaneEnergy(block, q, sums);
      addLaneLoadsOnI(out, static_cast<std::size_t>(i), block, q);
      const Vec3 force(block.fx[q], block.fy[q], block.fz[q]);
      const Vec3 lever = p.x_m[i] - block.arm_i[q] * b.frameNormal(k) - wall_reference(w);
      out.sums.wall_force_n[w] -= force;
      out.sums.wall_torque_nm[w] -= lever.cross(force) + Vec3(block.mx[q], block.my[q], block.mz[q]);
    }
    start += count;
  }
  out.sums.contact += sums;
  out.sums.bond_dissipated_j += dissipated_j;
  out.sums.bonds_broken += broken;
}

void World::addWallBondScalar(std::size_t k, ChunkLoads& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = wall_bonds_;
  const BondConstants constants(bond_params_);
  const int i = b.i[k], w = b.j[k];
  const std::size_t a = static_cast<std::size_t>(i);
  const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
  const double overlap = p.radius_m[i] - prox.distance_m;
  const double arm = p.radius_m[i] - 0.5 * overlap;
  const Vec3 v_rel = p.v_mps[i] - wall_velocity_mps_[w] - arm * p.omega_radps[i].cross(prox.normal);
  const Vec3 lever = p.x_m[i] - arm * prox.normal - (walls_[w].point_m + wall_offset_m_[w]);
  // The pair's contact state is its wall candidate's (a geometry bond with no candidate is beyond
  // the skin and does not touch, or its particle is kinematic: no contact at all).
  if (const int c = b.contact[k]; c >= 0)
  {
    WallContacts& candidates = contacts_.walls;
    const std::size_t row = static_cast<std::size_t>(c);
    if (overlap > 0.0)
    {
      candidates.touching[row] = 1;
      const ContactInput in{ prox.normal, overlap, v_rel, p.radius_m[i], p.mass_kg[i] };
      step::addWallContact(out, a, w, wall_params_[w], in, arm, lever, candidates.tangential_history_m[row],
                           increment_dt, out.sums.contact);
    }
    else
      step::separate(candidates.touching, candidates.tangential_history_m, row);
  }
  const BondLoads loads = updateBond(b, k, constants, prox.normal, v_rel, p.omega_radps[i], increment_dt);
  out.sums.bond_dissipated_j += loads.dissipated_j;
  if (loads.broken)
  {
    ++out.sums.bonds_broken;
    return;
  }
  out.force_n[a] += loads.force_n;
  out.torque_nm[a] += loads.moment_nm + arm * loads.force_n.cross(prox.normal);
  out.sums.wall_force_n[w] -= loads.force_n;
  out.sums.wall_torque_nm[w] -= lever.cross(loads.force_n) + loads.moment_nm;
}

// Bonds that failed in this step leave the tables here, at the end of the step, and only here.
void World::removeBrokenBonds()
{
  std::size_t failed = 0;
  for (const ChunkSums& sums : chunk_sums_)
    failed += sums.bonds_broken;
  if (failed == 0)
    return;  // the bond loops count failures, so a step without one scans nothing
  // Each failed bond is recorded and hands its pair's candidate back to the contact loops.
  const auto record = [&](const BondTable& table, bool pairs) {
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      if (table.state[k] != BondStatus::Broken)
        continue;
      if (pairs)
        step::handContactBack(table, k, contacts_.pairs);
      else
        step::handContactBack(table, k, contacts_.walls);
      BrokenBond broken;
      // The pair in the order the particles were added (addedOrder): the user's order.
      const bool swapped = pairs && added_position_[table.i[k]] > added_position_[table.j[k]];
      broken.id_a = particles_.id[swapped ? table.j[k] : table.i[k]];
      broken.id_b = pairs ? particles_.id[swapped ? table.i[k] : table.j[k]] : -1;
      broken.wall = pairs ? -1 : table.j[k];
      broken.time_s = time_s_;
      broken_bonds_.push_back(broken);
    }
  };
  record(pair_bonds_, true);
  record(wall_bonds_, false);
  pair_bonds_.removeBroken(settings_.threads);
  wall_bonds_.removeBroken(settings_.threads);
}

}  // namespace ice_ridge_dem
