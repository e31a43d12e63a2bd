#include "ice_ridge_dem/engine/bond_table.h"

#include <algorithm>
#include <type_traits>
#include <utility>

#include <omp.h>

#include "ice_ridge_dem/engine/table_rows.h"

namespace ice_ridge_dem
{
template <typename F>
void BondTable::forEachColumn(F&& f)
{
  f(i);
  f(j);
  f(strength_pa);
  for (std::vector<double>* column :
       { &normal_force_n, &twist_moment_nm, &shear_force_x_n, &shear_force_y_n, &shear_force_z_n,
         &bending_moment_x_nm, &bending_moment_y_nm, &bending_moment_z_nm, &normal_x, &normal_y, &normal_z,
         &radius_m, &max_separation_m, &damage })
    f(*column);
  f(state);
  f(contact);
}

void BondTable::visitColumns(ColumnVisitor& visitor)
{
  forEachColumn([&](auto& column) { visitor.column(column); });
}

void BondTable::reserve(std::size_t n)
{
  forEachColumn([n](auto& column) { column.reserve(n); });
}

void BondTable::add(int a, int b, const BondSection& bond_section, double strength, const Vec3& frame_normal)
{
  forEachColumn([](auto& column) { column.emplace_back(); });
  const std::size_t k = size() - 1;
  i[k] = a;
  j[k] = b;
  radius_m[k] = bond_section.radius_m;
  strength_pa[k] = strength;
  setTrial(k, BondTrial());
  setFrameNormal(k, frame_normal);
  setDamageState(k, BondDamage());
  contact[k] = -1;
}

std::size_t BondTable::removeBroken(int threads)
{
  // Column by column from the first failure on, in place: a tight loop per column instead of one
  // dispatch per bond and column; the bonds before the first failure do not move. Every column
  // reads the state column to know its survivors, so that one moves last.
  const std::size_t before = size();
  const auto first_broken = std::find(state.begin(), state.end(), BondStatus::Broken);
  if (first_broken == state.end())
    return 0;
  const std::size_t from = static_cast<std::size_t>(first_broken - state.begin());
  const auto keep = [&](auto& column) {
    std::size_t kept = from;
    for (std::size_t k = from; k < before; ++k)
      if (state[k] != BondStatus::Broken)
        column[kept++] = column[k];
    column.resize(kept);
  };
  // The columns are independent: the threads take every team-th one.
#pragma omp parallel num_threads(threads)
  {
    const int thread = omp_get_thread_num(), team = omp_get_num_threads();
    int index = 0;
    forEachColumn([&](auto& column) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(column)>, std::vector<BondStatus>>)
        if (index++ % team == thread)
          keep(column);
    });
  }
  keep(state);
  return before - size();
}

void BondTable::renumber(const std::vector<int>& new_index, bool pairs)
{
  for (std::size_t k = 0; k < size(); ++k)
  {
    i[k] = new_index[static_cast<std::size_t>(i[k])];
    if (!pairs)
      continue;
    j[k] = new_index[static_cast<std::size_t>(j[k])];
    if (i[k] < j[k])
      continue;
    std::swap(i[k], j[k]);
    for (std::vector<double>* column : { &shear_force_x_n, &shear_force_y_n, &shear_force_z_n, &bending_moment_x_nm,
                                         &bending_moment_y_nm, &bending_moment_z_nm, &normal_x, &normal_y, &normal_z })
      (*column)[k] = -(*column)[k];
  }
  gatherRows([this](auto f) { forEachColumn(f); },
             rowsSortedBy(size(), [this](std::size_t k) { return std::make_pair(i[k], j[k]); }));
}

BondSection BondTable::section(std::size_t k) const { return bondSection(radius_m[k]); }

BondTrial BondTable::trial(std::size_t k) const
{
  BondTrial t;
  t.normal_force_n = normal_force_n[k];
  t.shear_force_n = Vec3(shear_force_x_n[k], shear_force_y_n[k], shear_force_z_n[k]);
  t.twist_moment_nm = twist_moment_nm[k];
  t.bending_moment_nm = Vec3(bending_moment_x_nm[k], bending_moment_y_nm[k], bending_moment_z_nm[k]);
  return t;
}

void BondTable::setTrial(std::size_t k, const BondTrial& t)
{
  normal_force_n[k] = t.normal_force_n;
  shear_force_x_n[k] = t.shear_force_n.x();
  shear_force_y_n[k] = t.shear_force_n.y();
  shear_force_z_n[k] = t.shear_force_n.z();
  twist_moment_nm[k] = t.twist_moment_nm;
  bending_moment_x_nm[k] = t.bending_moment_nm.x();
  bending_moment_y_nm[k] = t.bending_moment_nm.y();
  bending_moment_z_nm[k] = t.bending_moment_nm.z();
}

void BondTable::setFrameNormal(std::size_t k, const Vec3& n)
{
  normal_x[k] = n.x();
  normal_y[k] = n.y();
  normal_z[k] = n.z();
}

BondDamage BondTable::damageState(std::size_t k) const
{
  BondDamage d;
  d.max_separation_m = max_separation_m[k];
  d.damage = damage[k];
  d.state = state[k];
  return d;
}

void BondTable::setDamageState(std::size_t k, const BondDamage& d)
{
  max_separation_m[k] = d.max_separation_m;
  damage[k] = d.damage;
  state[k] = d.state;
}
}  // namespace ice_ridge_dem
