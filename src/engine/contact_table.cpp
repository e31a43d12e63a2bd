#include "ice_ridge_dem/engine/contact_table.h"

#include <algorithm>
#include <stdexcept>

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

/// The rows of the old table that the new one carries: carried[k] is the old row of new row k's
/// key, or -1 for a new candidate.
template <typename OldKey>
std::vector<int> carriedRows(std::size_t old_size, OldKey old_key, const std::vector<ParticlePair>& proposed)
{
  std::vector<int> carried(proposed.size(), -1);
  mergeSorted(
      old_size, old_key, proposed.size(), [&](std::size_t k) { return proposed[k]; },
      [&](std::size_t from, std::size_t to) { carried[to] = static_cast<int>(from); });
  return carried;
}

/// Column `column` anew: row k holds old row carried[k], or `fresh` for a new candidate. Each
/// column is formed and swapped in alone, so that a rebuild holds one column twice at most, not a
/// second table.
template <typename T>
void carryColumn(std::vector<T>& column, const std::vector<int>& carried, const T& fresh)
{
  std::vector<T> next(carried.size());
  for (std::size_t k = 0; k < carried.size(); ++k)
    next[k] = carried[k] >= 0 ? column[static_cast<std::size_t>(carried[k])] : fresh;
  column.swap(next);
}

/// The first or second members of the proposed pairs as a column.
std::vector<int> pairMembers(const std::vector<ParticlePair>& proposed, bool first)
{
  std::vector<int> members(proposed.size());
  for (std::size_t k = 0; k < proposed.size(); ++k)
    members[k] = first ? proposed[k].first : proposed[k].second;
  return members;
}
}  // namespace

void ContactTable::replacePairs(const std::vector<ParticlePair>& proposed)
{
  const std::vector<int> carried =
      carriedRows(pairs.size(), [&](std::size_t k) { return ParticlePair(pairs.i[k], pairs.j[k]); }, proposed);
  carryColumn(pairs.tangential_history_m, carried, Vec3(Vec3::Zero()));
  carryColumn(pairs.touching, carried, std::uint8_t{ 0 });
  std::vector<std::uint8_t>(proposed.size(), 0).swap(pairs.bonded);
  std::vector<int>().swap(pairs.i);  // the old keys are no longer needed: free them first
  std::vector<int>().swap(pairs.j);
  pairs.i = pairMembers(proposed, true);
  pairs.j = pairMembers(proposed, false);
}

void ContactTable::replaceWallCandidates(const std::vector<ParticlePair>& proposed)
{
  const std::vector<int> carried = carriedRows(
      walls.size(), [&](std::size_t k) { return ParticlePair(walls.particle[k], walls.wall[k]); }, proposed);
  carryColumn(walls.tangential_history_m, carried, Vec3(Vec3::Zero()));
  carryColumn(walls.touching, carried, std::uint8_t{ 0 });
  std::vector<std::uint8_t>(proposed.size(), 0).swap(walls.bonded);
  walls.particle = pairMembers(proposed, true);
  walls.wall = pairMembers(proposed, false);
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

std::size_t ContactTable::touchingCount() const
{
  std::size_t count = 0;
  for (const std::vector<std::uint8_t>* touching : { &pairs.touching, &walls.touching })
    for (std::uint8_t t : *touching)
      count += t != 0 ? 1 : 0;
  return count;
}
}  // namespace ice_ridge_dem
