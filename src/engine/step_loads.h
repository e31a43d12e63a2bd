#pragma once
// Internal to the engine: what the interaction stages (step_contacts.cpp, step_bonds.cpp,
// step_interactions.cpp) share: where a chunk adds its loads and the named helpers of the fused
// gather-kernel-scatter loops.
#include <cstdint>
#include <vector>

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// Where one chunk's interaction loops add their loads: straight onto the particles' load
/// columns (no other chunk running at the same time touches those particles, work_split.h),
/// and into the chunk's own sums; the kernels' blocks are the running thread's.
struct World::ChunkLoads
{
  Vec3* force_n;
  Vec3* torque_nm;
  double* rolling_resistance_nm;
  ChunkSums& sums;
  KernelScratch& scratch;
};

namespace step
{
/// Beds from this many particles on have the contact and bond loops prefetch the partners a few
/// rows ahead (a prefetch changes no result). Measured: with the contact loop's, 80 000 blocks
/// (38 MB unbonded) stepped faster and 5000 (2.4 MB) slower; with the bond loop's, 80 000 (70 MB
/// bonded) and a million stepped faster (not tried below the threshold); between them not
/// measured. The path is covered by test_world's ABedBeyondTheCachesStepsTheSameOnAnyThreadCount,
/// whose bed a static_assert keeps at least this large.
constexpr std::size_t kPrefetchPartnersFromParticles = 50000;
/// The loads on particle i summed in registers while consecutive bonds share it (the tables are
/// sorted by i), written once: no chain of read-modify-writes through one memory slot.
struct RunningLoads
{
  int particle = -1;
  double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, rolling = 0.0;
  void add(const PairBondBlock& block, std::size_t q)
  {
    fx += block.fx[q], fy += block.fy[q], fz += block.fz[q];
    tx += block.tix[q], ty += block.tiy[q], tz += block.tiz[q];
    rolling += block.rolling_i[q];
  }
  template <typename Loads>
  void flushInto(Loads& out, int next_particle)
  {
    if (particle >= 0)
    {
      double* force = out.force_n[particle].data();
      double* torque = out.torque_nm[particle].data();
      force[0] += fx, force[1] += fy, force[2] += fz;
      torque[0] += tx, torque[1] += ty, torque[2] += tz;
      out.rolling_resistance_nm[particle] += rolling;
    }
    particle = next_particle;
    fx = fy = fz = tx = ty = tz = rolling = 0.0;
  }
};

/// Fills lane q of a kernel's block: the pair's offset, radii, relative velocity and spins.
template <typename Block>
inline void setLane(Block& block, std::size_t q, const Vec3& d, double radius_i_m, double radius_j_m, const Vec3& dv,
                    const Vec3& wi, const Vec3& wj)
{
  block.dx[q] = d.x(), block.dy[q] = d.y(), block.dz[q] = d.z();
  block.radius_i[q] = radius_i_m, block.radius_j[q] = radius_j_m;
  block.dvx[q] = dv.x(), block.dvy[q] = dv.y(), block.dvz[q] = dv.z();
  block.wix[q] = wi.x(), block.wiy[q] = wi.y(), block.wiz[q] = wi.z();
  block.wjx[q] = wj.x(), block.wjy[q] = wj.y(), block.wjz[q] = wj.z();
}

/// Lane q's contact energy terms into the sums.
template <typename Block, typename Sums>
inline void addLaneEnergy(const Block& block, std::size_t q, Sums& sums)
{
  sums.elastic_energy_j += block.elastic_energy[q];
  sums.damping_power_w += block.damping_power[q];
  sums.friction_power_w += block.friction_power[q];
}

/// Lane q's loads from a kernel's columns onto particle i ...
template <typename Loads, typename Block>
inline void addLaneLoadsOnI(Loads& out, std::size_t i, const Block& block, std::size_t q)
{
  double* force = out.force_n[i].data();
  double* torque = out.torque_nm[i].data();
  force[0] += block.fx[q], force[1] += block.fy[q], force[2] += block.fz[q];
  torque[0] += block.tix[q], torque[1] += block.tiy[q], torque[2] += block.tiz[q];
  out.rolling_resistance_nm[i] += block.rolling_i[q];
}

/// ... and onto its partner j (the force reversed).
template <typename Loads, typename Block>
inline void addLaneLoadsOnJ(Loads& out, std::size_t j, const Block& block, std::size_t q)
{
  double* force = out.force_n[j].data();
  double* torque = out.torque_nm[j].data();
  force[0] -= block.fx[q], force[1] -= block.fy[q], force[2] -= block.fz[q];
  torque[0] += block.tjx[q], torque[1] += block.tjy[q], torque[2] += block.tjz[q];
  out.rolling_resistance_nm[j] += block.rolling_j[q];
}

/// A candidate that no longer touches forgets its tangential history.
inline void separate(std::vector<std::uint8_t>& touching, std::vector<Vec3>& tangential_history_m, std::size_t k)
{
  if (touching[k])
  {
    touching[k] = 0;
    tangential_history_m[k].setZero();
  }
}

/// One touching wall contact of particle a with wall w by the scalar law: its loads onto the
/// particle and, reversed, onto the chunk's wall sums; `lever_m` runs from the wall's reference
/// point to the contact point.
template <typename Loads, typename Sums>
[[gnu::always_inline]] inline void addWallContact(Loads& out, std::size_t a, int w, const HertzMindlinParams& params,
                                                  const ContactInput& input, double arm_m, const Vec3& lever_m,
                                                  Vec3& tangential_history_m, double increment_dt, Sums& sums)
{
  const ContactOutput contact = hertzMindlinContact(params, input, tangential_history_m, increment_dt);
  const Vec3 force = contact.normal_force_n * input.normal + contact.tangential_force_n;
  out.force_n[a] += force;
  out.torque_nm[a] += arm_m * contact.tangential_force_n.cross(input.normal);
  out.rolling_resistance_nm[a] += rollingResistanceNm(params.rolling_friction, contact.elastic_normal_force_n, arm_m);
  out.sums.wall_force_n[w] -= force;
  out.sums.wall_torque_nm[w] -= lever_m.cross(force);
  sums.elastic_energy_j += contact.elastic_energy_j;
  sums.damping_power_w += contact.damping_power_w;
  sums.friction_power_w += contact.friction_power_w;
}

/// What the bond pipeline needs of the parameters, computed once per loop.
struct BondConstants
{
  explicit BondConstants(const BondParams& p)
    : params(p)
    , s_n(p.normal_stiffness_npm3)
    , s_t(p.shear_factor * p.normal_stiffness_npm3)
    , inverse_shear_factor_sq(p.shear_factor > 0.0 ? 1.0 / (p.shear_factor * p.shear_factor) : 0.0)
  {
  }
  const BondParams& params;
  double s_n, s_t, inverse_shear_factor_sq;
};

/// The kernels' constants for contacts with `contact` parameters.
inline PairBondKernelParams kernelParams(const HertzMindlinParams& contact, const BondConstants& bc,
                                         double increment_dt)
{
  return PairBondKernelParams{ contact, bc.s_n, bc.s_t, bc.inverse_shear_factor_sq, bc.params.compression_counts,
                               increment_dt, kBondBoundMargin };
}

/// A bond's pair candidate (without one, the pair is beyond the skin or has no contact at all) goes
/// back to the contact loop, with the contact state the bond loop kept in it.
template <typename Contacts>
void handContactBack(const BondTable& bonds, std::size_t k, Contacts& contacts)
{
  if (const int c = bonds.contact[k]; c >= 0)
    contacts.bonded[c] = 0;
}
}  // namespace step
}  // namespace ice_ridge_dem
