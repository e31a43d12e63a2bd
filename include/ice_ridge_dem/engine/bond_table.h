#pragma once

#include <cstdint>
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
/// particle indices, sorted; for geometry bonds j is the wall index. The state the step updates
/// is stored column by column (structure of arrays), so that the pair bond kernel runs on SIMD
/// lanes; section(), trial(), damageState() and frameNormal() give a bond's state as the
/// bond-law structs.
struct BondTable
{
  std::vector<int> i, j;
  std::vector<double> strength_pa;
  /// Undamaged loads on particle i in the frame of the stored normal (BondTrial, by column).
  std::vector<double> normal_force_n, twist_moment_nm;
  std::vector<double> shear_force_x_n, shear_force_y_n, shear_force_z_n;
  std::vector<double> bending_moment_x_nm, bending_moment_y_nm, bending_moment_z_nm;
  /// Contact normal (from j to i) of the stored frame.
  std::vector<double> normal_x, normal_y, normal_z;
  /// The bond disk's radius r_B; section(k) forms its BondSection (bond_law.h), and the pair
  /// kernel forms it per lane.
  std::vector<double> radius_m;
  /// Cohesive state (BondDamage, by column).
  std::vector<double> max_separation_m, damage;
  std::vector<BondStatus> state;
  /// Index of the bonded pair in the contact candidates (-1: not a candidate, so not touching),
  /// kept by ContactTable::linkBonds. The bonded pair's Hertz-Mindlin contact, which the bond
  /// loops evaluate with the bond, keeps its state (touching and the tangential history) in that
  /// candidate's row, the one place a contact's state is held: a failed bond only hands the row back to the
  /// contact loops. A bond without a candidate has no contact this step (beyond the skin, or
  /// between two kinematic bodies, which are never candidates).
  std::vector<int> contact;

  std::size_t size() const { return i.size(); }
  /// Room for `n` bonds in every column (add then allocates nothing up to n).
  void reserve(std::size_t n);
  void add(int a, int b, const BondSection& bond_section, double strength, const Vec3& frame_normal);
  /// Removes the bonds in state Broken, keeping the others in order; returns how many went.
  /// `threads` OpenMP threads move the columns (each a share of them; the result is the same).
  std::size_t removeBroken(int threads = 1);

  /// Follows a renumbering of the particles (World::reorderParticles): particle p is now
  /// new_index[p], for i and (`pairs`: a pair table) j. A pair whose order turns (new i > new j)
  /// is swapped and its state taken as seen from the other particle: the frame normal, the shear
  /// force and the bending moment reversed (the loads on j are those on i reversed), the normal
  /// force and twist, scalars along the normal, kept. The rows are sorted by (i, j) again.
  void renumber(const std::vector<int>& new_index, bool pairs);

  BondSection section(std::size_t k) const;
  BondTrial trial(std::size_t k) const;
  void setTrial(std::size_t k, const BondTrial& trial);
  Vec3 frameNormal(std::size_t k) const { return Vec3(normal_x[k], normal_y[k], normal_z[k]); }
  void setFrameNormal(std::size_t k, const Vec3& n);
  BondDamage damageState(std::size_t k) const;
  void setDamageState(std::size_t k, const BondDamage& d);

  /// Sees every column, in forEachColumn's order (the one list of columns, which add and
  /// removeBroken use too): how a checkpoint saves and loads the table (world_state.cpp), so
  /// that a column added to the list is saved with the others. A column of another element type
  /// than these needs an overload here (the build fails until it has one).
  struct ColumnVisitor
  {
    virtual ~ColumnVisitor() = default;
    virtual void column(std::vector<int>& c) = 0;
    virtual void column(std::vector<std::uint8_t>& c) = 0;
    virtual void column(std::vector<float>& c) = 0;
    virtual void column(std::vector<double>& c) = 0;
    virtual void column(std::vector<BondStatus>& c) = 0;
  };
  void visitColumns(ColumnVisitor& visitor);

private:
  /// Calls f on every column, so that add and removeBroken cannot miss one.
  template <typename F>
  void forEachColumn(F&& f);
};
}  // namespace ice_ridge_dem
