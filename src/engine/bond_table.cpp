#include "ice_ridge_dem/engine/bond_table.h"

namespace ice_ridge_dem
{
void BondTable::add(int a, int b, const BondSection& bond_section, double strength, const Vec3& frame_normal)
{
  i.push_back(a);
  j.push_back(b);
  section.push_back(bond_section);
  strength_pa.push_back(strength);
  trial.emplace_back();
  normal.push_back(frame_normal);
  damage.emplace_back();
  contact.push_back(-1);
}

std::size_t BondTable::removeBroken()
{
  const std::size_t before = size();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < size(); ++k)
  {
    if (damage[k].state == BondStatus::Broken)
      continue;
    if (kept != k)
    {
      i[kept] = i[k];
      j[kept] = j[k];
      section[kept] = section[k];
      strength_pa[kept] = strength_pa[k];
      trial[kept] = trial[k];
      normal[kept] = normal[k];
      damage[kept] = damage[k];
      contact[kept] = contact[k];
    }
    ++kept;
  }
  i.resize(kept);
  j.resize(kept);
  section.resize(kept);
  strength_pa.resize(kept);
  trial.resize(kept);
  normal.resize(kept);
  damage.resize(kept);
  contact.resize(kept);
  return before - kept;
}
}  // namespace ice_ridge_dem
