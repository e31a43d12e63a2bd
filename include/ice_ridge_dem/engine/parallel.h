#pragma once

#include <cstddef>

namespace ice_ridge_dem
{
/// Work is split into this many fixed chunks whatever the thread count, and partial sums are
/// combined in chunk order, so results are bitwise identical with one thread or two.
constexpr int kWorkChunks = 2;

/// Runs body(chunk, begin, end) for the kWorkChunks fixed ranges of [0, n), on up to `threads`
/// OpenMP threads. The body must not throw.
template <typename Body>
void forEachChunk(std::size_t n, int threads, Body&& body)
{
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 0; c < kWorkChunks; ++c)
    body(c, n * static_cast<std::size_t>(c) / kWorkChunks, n * static_cast<std::size_t>(c + 1) / kWorkChunks);
}
}  // namespace ice_ridge_dem
