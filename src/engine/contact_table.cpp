#include "ice_ridge_dem/engine/contact_table.h"

#include <algorithm>
#include <stdexcept>

#include "ice_ridge_dem/engine/contact_law.h"

namespace ice_ridge_dem
{
namespace
{
/// Walks two lists sorted by key and calls carry(old_index, new_index) for keys in both.
template <typename OldKey, typename NewKey, typename Carry>
void mergeSorted(std::size_t old_size, OldKey old_key, std::size_t new_size, NewKey new_key, Carry carry)
{
  std::size_t a = 0;
  for (std::size_t b = 0; b < new_size && a < old_size; ++b)
  {
    while (a < old_size && old_key(a) < new_key(b))
      ++a;
    if (a < old_size && old_key(a) == new_key(b))
      carry(a, b);
  }
}
}  // namespace

void ContactTable::replacePairs(const std::vector<ParticlePair>& proposed, const ParticleStore& particles)
{
  PairContacts& next = next_pairs_;
  const std::size_t n = proposed.size();
  next.i.resize(n);
  next.j.resize(n);
  next.radius_eff_m.resize(n);
  next.mass_eff_kg.resize(n);
  next.tangential_history_m.assign(n, Vec3::Zero());
  next.touching.assign(n, 0);
  next.bonded.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k)
  {
    const int a = proposed[k].first, b = proposed[k].second;
    next.i[k] = a;
    next.j[k] = b;
    const double ra = particles.radius_m[a], rb = particles.radius_m[b];
    next.radius_eff_m[k] = effectiveRadiusM(ra, rb);
    next.mass_eff_kg[k] = pairMassEffKg(particles.inv_mass_per_kg[a], particles.inv_mass_per_kg[b]);
  }
  mergeSorted(
      pairs.size(), [&](std::size_t k) { return ParticlePair(pairs.i[k], pairs.j[k]); }, n,
      [&](std::size_t k) { return proposed[k]; },
      [&](std::size_t from, std::size_t to) {
        next.tangential_history_m[to] = pairs.tangential_history_m[from];
        next.touching[to] = pairs.touching[from];
      });
  std::swap(pairs, next);
}

void ContactTable::replaceWallCandidates(const std::vector<ParticlePair>& proposed)
{
  WallContacts& next = next_walls_;
  const std::size_t n = proposed.size();
  next.particle.resize(n);
  next.wall.resize(n);
  next.tangential_history_m.assign(n, Vec3::Zero());
  next.touching.assign(n, 0);
  next.bonded.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k)
  {
    next.particle[k] = proposed[k].first;
    next.wall[k] = proposed[k].second;
  }
  mergeSorted(
      walls.size(), [&](std::size_t k) { return ParticlePair(walls.particle[k], walls.wall[k]); }, n,
      [&](std::size_t k) { return proposed[k]; },
      [&](std::size_t from, std::size_t to) {
        next.tangential_history_m[to] = walls.tangential_history_m[from];
        next.touching[to] = walls.touching[from];
      });
  std::swap(walls, next);
}

namespace
{
void linkTable(BondTable& bonds, const std::vector<int>& first, const std::vector<int>& second,
               std::vector<std::uint8_t>& bonded)
{
  const auto bond_key = [&](std::size_t k) { return ParticlePair(bonds.i[k], bonds.j[k]); };
  for (std::size_t k = 1; k < bonds.size(); ++k)
    if (!(bond_key(k - 1) < bond_key(k)))
      throw std::logic_error("ContactTable::linkBonds: bonds are not sorted by (i, j)");
  std::fill(bonded.begin(), bonded.end(), 0);
  std::fill(bonds.contact.begin(), bonds.contact.end(), -1);
  mergeSorted(
      first.size(), [&](std::size_t k) { return ParticlePair(first[k], second[k]); }, bonds.size(), bond_key,
      [&](std::size_t candidate, std::size_t bond) {
        bonds.contact[bond] = static_cast<int>(candidate);
        bonded[candidate] = 1;
      });
}
}  // namespace

void ContactTable::linkBonds(BondTable& pair_bonds, BondTable& wall_bonds)
{
  linkTable(pair_bonds, pairs.i, pairs.j, pairs.bonded);
  linkTable(wall_bonds, walls.particle, walls.wall, walls.bonded);
}

void ContactTable::renumber(const std::vector<int>& new_index)
{
  for (std::size_t k = 0; k < pairs.size(); ++k)
  {
    int& a = pairs.i[k];
    int& b = pairs.j[k];
    a = new_index[static_cast<std::size_t>(a)];
    b = new_index[static_cast<std::size_t>(b)];
    if (a > b)
    {
      std::swap(a, b);
      pairs.tangential_history_m[k] = -pairs.tangential_history_m[k];
    }
  }
  gatherRows([&](auto f) { forEachPairContactColumn(pairs, f); },
             rowsSortedBy(pairs.size(), [&](std::size_t k) { return ParticlePair(pairs.i[k], pairs.j[k]); }));
  for (int& p : walls.particle)
    p = new_index[static_cast<std::size_t>(p)];
  gatherRows([&](auto f) { forEachWallContactColumn(walls, f); },
             rowsSortedBy(walls.size(), [&](std::size_t k) { return ParticlePair(walls.particle[k], walls.wall[k]); }));
}

std::size_t ContactTable::unbondedTouchingCount() const
{
  std::size_t count = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k)
    count += pairs.touching[k] && !pairs.bonded[k] ? 1 : 0;
  for (std::size_t k = 0; k < walls.size(); ++k)
    count += walls.touching[k] && !walls.bonded[k] ? 1 : 0;
  return count;
}
}  // namespace ice_ridge_dem
