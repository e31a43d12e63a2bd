// The stages "contact forces" and "bond forces" of every chunk, run in two colours (work_split.h),
// and the chunks' sums added up in chunk order.
#include <algorithm>
#include <array>

#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/work_split.h"
#include "ice_ridge_dem/engine/world.h"
#include "step_loads.h"

namespace ice_ridge_dem
{
void World::ChunkSums::reset(std::size_t wall_count)
{
  wall_force_n.assign(wall_count, Vec3::Zero());
  wall_torque_nm.assign(wall_count, Vec3::Zero());
  contact = ContactSums();
  bond_dissipated_j = 0.0;
  bonds_broken = 0;
}

namespace
{
/// Where each chunk's run of a table sorted by particle begins: at[c] is the first entry whose
/// particle is at or past chunk c's first particle.
void chunkStarts(const std::vector<int>& sorted_particle, const std::vector<std::size_t>& cuts,
                 std::vector<std::size_t>& at)
{
  at.resize(cuts.size());
  for (std::size_t c = 0; c < cuts.size(); ++c)
    at[c] = static_cast<std::size_t>(
        std::lower_bound(sorted_particle.begin(), sorted_particle.end(), static_cast<int>(cuts[c])) -
        sorted_particle.begin());
}
}  // namespace

// The loads go straight onto the particles' columns (cleared by kickAndDrift), the chunks' other
// sums into their ChunkSums. The first evaluation (increment_dt = 0, t = 0) adds no history or
// bond increment, no kick and no energy flow: nothing has moved yet.
void World::addLoadsAndKick(double increment_dt, bool closing_kick)
{
  if (chunk_cuts_.empty() || chunk_cuts_.back() != particles_.size())
    balanceChunks(false);
  const int chunks = static_cast<int>(chunk_cuts_.size()) - 1;
  std::array<std::vector<std::size_t>, 4>& at = chunk_table_starts_;
  chunkStarts(contacts_.pairs.i, chunk_cuts_, at[0]);
  chunkStarts(pair_bonds_.i, chunk_cuts_, at[1]);
  chunkStarts(contacts_.walls.particle, chunk_cuts_, at[2]);
  chunkStarts(wall_bonds_.i, chunk_cuts_, at[3]);
  chunk_sums_.resize(static_cast<std::size_t>(chunks));
  passes_.resize(static_cast<std::size_t>(chunks));
  prepareBodyLoads();
  ParticleStore& p = particles_;
  forEachColouredChunk(chunks, settings_.threads, chunk_marks_, [&](int c, int thread) {
    ChunkSums& sums = chunk_sums_[c];
    sums.reset(walls_.size());
    ChunkLoads out{ p.force_n.data(), p.torque_nm.data(), p.rolling_resistance_nm.data(), sums, *scratch_[thread] };
    addPairContacts(at[0][c], at[0][c + 1], out, increment_dt);
    addPairBonds(at[1][c], at[1][c + 1], out, increment_dt);
    addWallContacts(at[2][c], at[2][c + 1], out, increment_dt);
    addWallBonds(at[3][c], at[3][c + 1], out, increment_dt);
    const ChunkRange done = chunksCompletedBy(c, chunks);
    for (int q = done.first; q < done.last; ++q)
      passes_[q] = addBodyLoadsAndKick(chunk_cuts_[q], chunk_cuts_[q + 1], closing_kick);
  });
  if (!clumps_.empty())
    addClumpLoadsAndKick(closing_kick);  // every member has its loads now

  ContactSums contact;
  double bond_dissipated_j = 0.0;
  std::fill(wall_force_n_.begin(), wall_force_n_.end(), Vec3::Zero());
  std::fill(wall_torque_nm_.begin(), wall_torque_nm_.end(), Vec3::Zero());
  for (const ChunkSums& sums : chunk_sums_)
  {
    for (std::size_t w = 0; w < walls_.size(); ++w)
    {
      wall_force_n_[w] += sums.wall_force_n[w];
      wall_torque_nm_[w] += sums.wall_torque_nm[w];
    }
    contact += sums.contact;
    bond_dissipated_j += sums.bond_dissipated_j;
  }
  elastic_energy_j_ = contact.elastic_energy_j;
  if (closing_kick)
    addBodyPowers();
  if (increment_dt == 0.0)
    return;
  // A moving wall does work on the particles: power = -(load on the wall) . its velocity.
  double wall_power_w = 0.0;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    wall_power_w -= wall_force_n_[w].dot(wall_velocity_mps_[w]);
  accumulated_.bond_dissipated_j += bond_dissipated_j;
  accumulated_.damping_dissipated_j += contact.damping_power_w * increment_dt;
  accumulated_.friction_dissipated_j += contact.friction_power_w * increment_dt;
  accumulated_.boundary_work_j += wall_power_w * increment_dt;
}
}  // namespace ice_ridge_dem
