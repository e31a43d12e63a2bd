#pragma once

#include <cstdint>
#include <vector>

#include "ice_ridge_dem/engine/bond_table.h"
#include "ice_ridge_dem/engine/contact_law.h"
#include "ice_ridge_dem/engine/neighbor_search.h"
#include "ice_ridge_dem/engine/table_rows.h"

namespace ice_ridge_dem
{
/// Candidate particle pairs with their tangential history: every contact's state, bonded or not
/// (R* and m* are formed per step from the particles, formPairConstants). A bonded candidate's
/// contact is evaluated by its bond's loop (BondTable::contact links them), which reads and
/// writes its row here, until the bond fails. A pair's history exists while it touches: created
/// on first touch and erased when it separates.
struct PairContacts
{
  std::vector<int> i, j;                   ///< particle indices, i < j, sorted
  std::vector<Vec3> tangential_history_m;  ///< Mindlin spring xi
  std::vector<std::uint8_t> touching;
  std::vector<std::uint8_t> bonded;        ///< 1: a bond loop evaluates this contact

  std::size_t size() const { return i.size(); }
};

/// Candidate particle-wall contacts, the same bookkeeping with R* = R_i and m* = m_i.
struct WallContacts
{
  std::vector<int> particle, wall;
  std::vector<Vec3> tangential_history_m;
  std::vector<std::uint8_t> touching;
  std::vector<std::uint8_t> bonded;

  std::size_t size() const { return particle.size(); }
};

/// Calls f on every column of a pair contact table (PairContacts or its const), in one order:
/// the one list, which checkpoints (world_state.cpp) and reordering (ContactTable::renumber) walk.
template <typename Store, typename F>
void forEachPairContactColumn(Store& c, F&& f)
{
  f(c.i);
  f(c.j);
  f(c.tangential_history_m);
  f(c.touching);
  f(c.bonded);
}

/// The same list for a wall contact table.
template <typename Store, typename F>
void forEachWallContactColumn(Store& c, F&& f)
{
  f(c.particle);
  f(c.wall);
  f(c.tangential_history_m);
  f(c.touching);
  f(c.bonded);
}

/// Owns every contact's state across neighbour rebuilds.
class ContactTable
{
public:
  PairContacts pairs;
  WallContacts walls;

  /// Replaces the candidate pairs with `proposed` (sorted), keeping the history of pairs in both.
  void replacePairs(const std::vector<ParticlePair>& proposed);
  /// Replaces the wall candidates with `proposed` (sorted by particle, then wall), keeping history.
  void replaceWallCandidates(const std::vector<ParticlePair>& proposed);
  /// Links each bond to the contact candidate of the same pair (BondTable::contact) and marks
  /// those candidates bonded (every other candidate unbonded); after every change of the
  /// candidates, a formation of bonds and a checkpoint's load. Removing broken bonds needs none
  /// (the candidates stay, each failed bond's candidate is unmarked). Both tables must be sorted
  /// by (i, j).
  void linkBonds(BondTable& pair_bonds, BondTable& wall_bonds);
  /// Number of pairs and wall contacts touching now, bonded or not.
  std::size_t touchingCount() const;
  /// Follows a renumbering of the particles (World::reorderParticles): particle p is now
  /// new_index[p]. A pair whose order turns (new i > new j) is swapped with its history reversed
  /// (the history is i's displacement relative to j); both tables are sorted again. The bonds
  /// must be linked again afterwards (linkBonds).
  void renumber(const std::vector<int>& new_index);
};
}  // namespace ice_ridge_dem
