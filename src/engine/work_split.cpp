#include "ice_ridge_dem/engine/work_split.h"

#include <algorithm>
#include <stdexcept>

namespace ice_ridge_dem
{
std::size_t chunkReach(const std::vector<std::size_t>& reach, std::size_t begin, std::size_t end)
{
  std::size_t farthest = begin == 0 ? 0 : begin - 1;
  for (std::size_t i = begin; i < end; ++i)
    farthest = std::max(farthest, reach[i]);
  return farthest;
}

std::vector<std::size_t> colouredChunkCuts(const std::vector<double>& cost, const std::vector<std::size_t>& reach,
                                           int chunks)
{
  if (chunks < 1 || chunks > kMaxWorkChunks)
    throw std::invalid_argument("colouredChunkCuts: chunks must be in [1, kMaxWorkChunks]");
  if (reach.size() != cost.size())
    throw std::invalid_argument("colouredChunkCuts: cost and reach differ in size");
  const std::size_t n = cost.size();
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    prefix[i + 1] = prefix[i] + cost[i];
  std::vector<std::size_t> cuts(static_cast<std::size_t>(chunks) + 1, n);
  cuts[0] = 0;
  for (int c = 0; c + 1 < chunks; ++c)
  {
    const std::size_t begin = cuts[c];
    const double share = (prefix[n] - prefix[begin]) / static_cast<double>(chunks - c);
    // The first end at which the chunk holds its share (at least one particle of cost).
    std::size_t end = static_cast<std::size_t>(
        std::lower_bound(prefix.begin() + static_cast<std::ptrdiff_t>(begin), prefix.end(), prefix[begin] + share) -
        prefix.begin());
    if (c >= 1)
      end = std::max(end, chunkReach(reach, cuts[c - 1], cuts[c]) + 1);
    cuts[c + 1] = std::clamp(end, begin, n);
  }
  return cuts;
}
}  // namespace ice_ridge_dem
