#pragma once

#include <cstddef>

namespace ice_ridge_dem
{
/// Work is split into this many fixed chunks whatever the thread count, and partial sums are
/// combined in chunk order, so results are bitwise identical with one thread or two.
constexpr int kWorkChunks = 2;

/// Runs body(chunk) for the kWorkChunks chunks on up to `threads` OpenMP threads; with two
/// threads, chunk c always runs on thread c, so that a thread keeps the same data in its cache
/// from stage to stage. The body must not throw.
template <typename Body>
void forEachChunk(int threads, Body&& body)
{
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 0; c < kWorkChunks; ++c)
    body(c);
}

/// forEachChunk over the ranges [0, split) and [split, n) (split <= n): body(chunk, begin, end).
template <typename Body>
void forEachRange(std::size_t n, std::size_t split, int threads, Body&& body)
{
  static_assert(kWorkChunks == 2, "two ranges");
  forEachChunk(threads, [&](int c) { body(c, c == 0 ? 0 : split, c == 0 ? split : n); });
}
}  // namespace ice_ridge_dem
