#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace ice_ridge_dem
{
// Rows of the engine's column tables (particles, contacts, bonds) moved together: a table hands
// its one list of columns (forEachParticleColumn, forEachPairContactColumn, ...) as `each`.

/// The rows [0, n) in the order of their keys (distinct, so the order is total).
template <typename Key>
std::vector<std::size_t> rowsSortedBy(std::size_t n, Key key)
{
  std::vector<std::size_t> rows(n);
  for (std::size_t k = 0; k < n; ++k)
    rows[k] = k;
  std::sort(rows.begin(), rows.end(), [&key](std::size_t a, std::size_t b) { return key(a) < key(b); });
  return rows;
}

/// Moves the rows of every column `each` walks so that row k holds what row rows[k] held.
template <typename Each>
void gatherRows(Each each, const std::vector<std::size_t>& rows)
{
  each([&rows](auto& column) {
    std::remove_reference_t<decltype(column)> moved;
    moved.reserve(rows.size());
    for (std::size_t k : rows)
      moved.push_back(column[k]);
    column.swap(moved);
  });
}
}  // namespace ice_ridge_dem
