#pragma once

#include <cstdint>
#include <vector>

#include "ice_ridge_dem/engine/bond_table.h"
#include "ice_ridge_dem/engine/contact_law.h"
#include "ice_ridge_dem/engine/neighbor_search.h"
#include "ice_ridge_dem/engine/particles.h"

namespace ice_ridge_dem
{
/// Candidate particle pairs with their per-pair constants and tangential history. A bonded
/// candidate's contact state is held by its bond (BondTable) until the bond fails: its own
/// touching flag and history are stale meanwhile (ContactTable::unbondedTouchingCount skips it). A pair's
/// history exists while it touches: created on first touch and erased when it separates.
struct PairContacts
{
  std::vector<int> i, j;                   ///< particle indices, i < j, sorted
  std::vector<double> radius_eff_m;        ///< R*
  std::vector<double> mass_eff_kg;         ///< m* (a kinematic partner counts as infinitely heavy)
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

/// Owns every contact's state across neighbour rebuilds.
class ContactTable
{
public:
  PairContacts pairs;
  WallContacts walls;

  /// Replaces the candidate pairs with `proposed` (sorted), keeping the history of pairs in both.
  void replacePairs(const std::vector<ParticlePair>& proposed, const ParticleStore& particles);
  /// Replaces the wall candidates with `proposed` (sorted by particle, then wall), keeping history.
  void replaceWallCandidates(const std::vector<ParticlePair>& proposed);
  /// Links each bond to the contact candidate of the same pair (BondTable::contact) and marks
  /// those candidates bonded; after every change of the candidates or the bonds. Both tables
  /// must be sorted by (i, j).
  void linkBonds(BondTable& pair_bonds, BondTable& wall_bonds);
  /// Number of unbonded pairs and wall contacts touching now (World::touchingContactCount adds
  /// the bonded ones).
  std::size_t unbondedTouchingCount() const;

private:
  PairContacts next_pairs_;
  WallContacts next_walls_;
};
}  // namespace ice_ridge_dem
