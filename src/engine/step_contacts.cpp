// Stage "contact forces": the Hertz-Mindlin contacts of unbonded candidates, per chunk.
#include <array>

#include "ice_ridge_dem/engine/world.h"
#include "step_loads.h"

namespace ice_ridge_dem
{
using step::addLaneEnergy;
using step::addLaneLoadsOnI;
using step::addLaneLoadsOnJ;
using step::separate;
using step::setLane;

namespace
{
/// How many candidates ahead the contact loop prefetches: about twelve particles' rows. Measured
/// against 24, interleaved: bonded beds of 80 000 and a million stepped 2-3 % faster, unbonded
/// ones the same.
constexpr std::size_t kPrefetchDistance = 48;
}  // namespace

// Touching pairs go to the SIMD contact kernel (pair_bond_kernel.h) in blocks, and their loads
// are added in candidate order. The partner j > i of a candidate leads the walk by up to two slabs
// of particles (orderInSlabs), so in a bed beyond the caches it is first read from memory: in a
// large bed the loop prefetches the partner's position and load a few candidates ahead (a prefetch
// changes no result). In a bed the caches hold it only costs: 5000 blocks stepped about 5 % slower.
void World::addPairContacts(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  PairContacts& c = contacts_.pairs;
  const PairBondKernelParams kernel =
      step::kernelParams(pair_params_, step::BondConstants(bond_params_), increment_dt);
  PairContactBlock& block = out.scratch.contact_block;
  std::array<std::size_t, kBondBlock> candidate;
  std::size_t count = 0;
  ContactSums sums;
  const auto flush = [&]() {
    formPairConstants(block, count);
    pairContactKernel(kernel, block, count);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = candidate[q];
      c.tangential_history_m[k] = Vec3(block.hx[q], block.hy[q], block.hz[q]);
      addLaneLoadsOnI(out, static_cast<std::size_t>(c.i[k]), block, q);
      addLaneLoadsOnJ(out, static_cast<std::size_t>(c.j[k]), block, q);
      addLaneEnergy(block, q, sums);
    }
    count = 0;
  };
  const bool prefetch = p.size() >= step::kPrefetchPartnersFromParticles;
  const int* const partner = c.j.data();
  for (std::size_t k = begin; k < end; ++k)
  {
    if (prefetch && k + kPrefetchDistance < end)
    {
      const int ahead = partner[k + kPrefetchDistance];
      __builtin_prefetch(p.x_m.data() + ahead);
      __builtin_prefetch(out.force_n + ahead, 1);
    }
    if (c.bonded[k])
      continue;  // evaluated by the bond loop
    const int i = c.i[k], j = partner[k];
    const Vec3 d = p.x_m[i] - p.x_m[j];
    const double r_sum = p.radius_m[i] + p.radius_m[j];
    if (d.squaredNorm() >= r_sum * r_sum)
    {
      separate(c.touching, c.tangential_history_m, k);
      continue;
    }
    c.touching[k] = 1;
    setLane(block, count, d, p.radius_m[i], p.radius_m[j], p.v_mps[i] - p.v_mps[j], p.omega_radps[i],
            p.omega_radps[j]);
    block.inv_mass_i[count] = p.inv_mass_per_kg[i], block.inv_mass_j[count] = p.inv_mass_per_kg[j];
    const Vec3& h = c.tangential_history_m[k];
    block.hx[count] = h.x(), block.hy[count] = h.y(), block.hz[count] = h.z();
    candidate[count++] = k;
    if (count == kBondBlock)
      flush();
  }
  flush();
  out.sums.contact += sums;
}

void World::addWallContacts(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  WallContacts& c = contacts_.walls;
  ContactSums sums;
  for (std::size_t k = begin; k < end; ++k)
  {
    if (c.bonded[k])
      continue;  // evaluated by the wall bond loop
    const int i = c.particle[k], w = c.wall[k];
    const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
    const double overlap = p.radius_m[i] - prox.distance_m;
    if (overlap <= 0.0)
    {
      separate(c.touching, c.tangential_history_m, k);
      continue;
    }
    c.touching[k] = 1;
    const double arm = p.radius_m[i] - 0.5 * overlap;
    const Vec3 v_rel = p.v_mps[i] - wall_velocity_mps_[w] - arm * p.omega_radps[i].cross(prox.normal);
    const ContactInput in{ prox.normal, overlap, v_rel, p.radius_m[i], p.mass_kg[i] };
    const Vec3 lever = p.x_m[i] - arm * prox.normal - (walls_[w].point_m + wall_offset_m_[w]);
    step::addWallContact(out, static_cast<std::size_t>(i), w, wall_params_[w], in, arm, lever,
                         c.tangential_history_m[k], increment_dt, sums);
  }
  out.sums.contact += sums;
}
}  // namespace ice_ridge_dem
