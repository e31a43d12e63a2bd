// Stage "neighbours": the candidate pairs and wall contacts when the skin is used up, and the
// interaction chunks balanced anew on them.
#include <algorithm>

#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
void World::updateNeighbors()
{
  double max_drift_sq = 0.0;
  for (const Drift& drift : drift_)
    max_drift_sq = std::max(max_drift_sq, drift.max_sq_m2);
  const bool rebuild = drift_current_
                           ? neighbors_.needsRebuild(particles_.size(), max_drift_sq, wall_travel_since_build_m_)
                           : neighbors_.needsRebuild(particles_, wall_travel_since_build_m_);
  drift_current_ = false;
  if (!rebuild)
    return;
  // A position that is not finite (the drift of a run gone unstable) has no cell: the rebuild
  // waits, and this step's stability check stops the run naming the particle.
  if (NeighborSearch::firstNonFinitePosition(particles_) < particles_.size())
    return;
  resortIfDegraded();
  neighbors_.proposePairs(particles_, proposed_, false, settings_.threads);
  if (!clumps_.empty())
    removeSameClumpPairs(proposed_);
  contacts_.replacePairs(proposed_);
  std::vector<ParticlePair>().swap(proposed_);  // not kept between builds: memory the size of the table's keys
  // The wall candidates on the step's threads, a fixed range of particles per chunk, joined in
  // chunk order: the list a single loop over the particles gives.
  const double reach_extra = settings_.skin_m;
  std::vector<std::vector<ParticlePair>> near_walls(static_cast<std::size_t>(settings_.work_chunks));
  if (!walls_.empty())
  {
    forEachChunk(particles_.size(), settings_.work_chunks, settings_.threads,
                 [&](int chunk, std::size_t begin, std::size_t end) {
                   std::vector<ParticlePair>& found = near_walls[static_cast<std::size_t>(chunk)];
                   for (std::size_t i = begin; i < end; ++i)
                   {
                     if (particles_.kinematic[i])
                       continue;
                     for (std::size_t k = 0; k < walls_.size(); ++k)
                     {
                       const WallProximity w = wallProximity(walls_[k], wall_offset_m_[k], particles_.x_m[i]);
                       if (w.distance_m < particles_.radius_m[i] + reach_extra)
                         found.emplace_back(static_cast<int>(i), static_cast<int>(k));
                     }
                   }
                 });
  }
  for (const std::vector<ParticlePair>& found : near_walls)
    proposed_.insert(proposed_.end(), found.begin(), found.end());
  contacts_.replaceWallCandidates(proposed_);
  std::vector<ParticlePair>().swap(proposed_);
  contacts_.linkBonds(pair_bonds_, wall_bonds_);
  wall_travel_since_build_m_ = 0.0;
  balanceChunks(true);
}

// The chunks take equal shares of the expected work, in costs measured on the paper keel (units
// of an untouched candidate pair, about 1 ns): a touching contact 6, a pair bond with its contact
// (SIMD kernel) 32, a geometry bond 45 (the kernel plus the wall's proximity). The reach of a
// particle is its farthest partner, candidate or bonded. Both depend only on the state, so the
// cuts are deterministic. At a neighbour rebuild (measure_order) the same walk measures the order:
// the mean index gap j - i of the candidate pairs and pair bonds, against its value at the first
// rebuild after the last sort that found any; once it has grown past settings_.resort_gap_factor
// times that, the next rebuild sorts the particles again (resortIfDegraded).
void World::balanceChunks(bool measure_order)
{
  const std::size_t n = particles_.size();
  const PairContacts& pairs = contacts_.pairs;
  const WallContacts& wall_contacts = contacts_.walls;
  std::vector<double>& cost = chunk_cost_;
  std::vector<std::size_t>& reach = chunk_reach_;
  cost.assign(n, 0.0);
  reach.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    reach[i] = i;
  double gap_sum = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    cost[pairs.i[k]] += pairs.bonded[k] ? 0.0 : pairs.touching[k] ? 6.0 : 1.0;
    reach[pairs.i[k]] = std::max(reach[pairs.i[k]], static_cast<std::size_t>(pairs.j[k]));
    gap_sum += static_cast<double>(pairs.j[k] - pairs.i[k]);
  }
  for (std::size_t k = 0; k < wall_contacts.size(); ++k)
    cost[wall_contacts.particle[k]] += wall_contacts.bonded[k] ? 0.0 : wall_contacts.touching[k] ? 6.0 : 1.5;
  for (std::size_t k = 0; k < pair_bonds_.size(); ++k)
  {
    cost[pair_bonds_.i[k]] += 32.0;
    reach[pair_bonds_.i[k]] = std::max(reach[pair_bonds_.i[k]], static_cast<std::size_t>(pair_bonds_.j[k]));
    gap_sum += static_cast<double>(pair_bonds_.j[k] - pair_bonds_.i[k]);
  }
  for (int i : wall_bonds_.i)
    cost[i] += 45.0;
  chunk_cuts_ = colouredChunkCuts(cost, reach, settings_.work_chunks);
  if (!measure_order)
    return;
  const std::size_t gaps = pairs.size() + pair_bonds_.size();
  order_gap_ = gaps > 0 ? gap_sum / static_cast<double>(gaps) : 0.0;
  if (order_gap_at_sort_ == 0.0)
    order_gap_at_sort_ = order_gap_;
  else if (settings_.resort_gap_factor > 0.0 && order_gap_ > settings_.resort_gap_factor * order_gap_at_sort_)
    resort_due_ = true;
}
}  // namespace ice_ridge_dem
