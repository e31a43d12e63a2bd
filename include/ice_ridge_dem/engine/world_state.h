#pragma once

#include <cstddef>

namespace ice_ridge_dem
{
/// How many columns World::saveState writes for each table (world_state.cpp keeps one list per
/// table, used by both saveState and loadState). A test compares them with the tables' members,
/// so that a member added to a table and not to its list fails it instead of being left out of
/// checkpoints.
struct SavedColumnCounts
{
  std::size_t particles = 0;      ///< ParticleStore, its schedules included
  std::size_t pair_contacts = 0;  ///< PairContacts
  std::size_t wall_contacts = 0;  ///< WallContacts
  std::size_t bonds = 0;          ///< BondTable (its forEachColumn)
  std::size_t energy_terms = 0;   ///< EnergyReport
};
SavedColumnCounts savedColumnCounts();
}  // namespace ice_ridge_dem
