#pragma once

#include <vector>

#include "ice_ridge_dem/engine/bond_law.h"

namespace ice_ridge_dem
{
/// A bond that failed, kept for reports: stable particle ids (id_b = -1 for a geometry bond).
struct BrokenBond
{
  int id_a = 0;
  int id_b = -1;
  int wall = -1;  ///< wall index of a geometry bond, -1 for a particle pair
  double time_s = 0.0;
};

/// Freeze bonds, a table of their own (not a flag on contacts). For particle pairs, i < j are
/// particle indices, sorted; for geometry bonds j is the wall index.
struct BondTable
{
  std::vector<int> i, j;
  std::vector<BondSection> section;
  std::vector<double> strength_pa;
  std::vector<BondTrial> trial;    ///< undamaged loads on particle i, in the frame of `normal`
  std::vector<Vec3> normal;        ///< contact normal (from j to i) of the stored frame
  std::vector<BondDamage> damage;
  /// Index of the bonded pair in the contact candidates (-1: not a candidate, so not touching),
  /// kept by ContactTable::linkBonds; the bond loops evaluate that contact with the bond.
  std::vector<int> contact;

  std::size_t size() const { return i.size(); }
  void add(int a, int b, const BondSection& bond_section, double strength, const Vec3& frame_normal);
  /// Removes the bonds in state Broken, keeping the others in order; returns how many went.
  std::size_t removeBroken();
};
}  // namespace ice_ridge_dem
