#pragma once

#include <cstddef>

#include <omp.h>

namespace ice_ridge_dem
{
/// Most threads a step may use (a run asks for at most this many).
constexpr int kMaxThreads = 64;

/// Runs body(chunk, begin, end) for `chunks` fixed, even ranges of [0, n) on up to `threads`
/// OpenMP threads, consecutive chunks on one thread. The ranges depend on n and `chunks`
/// only, so per-chunk partial sums combined in chunk order do not depend on the thread count.
/// The body must not throw.
template <typename Body>
void forEachChunk(std::size_t n, int chunks, int threads, Body&& body)
{
  const std::size_t count = static_cast<std::size_t>(chunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int c = 0; c < chunks; ++c)
    body(c, n * static_cast<std::size_t>(c) / count, n * static_cast<std::size_t>(c + 1) / count);
}

/// Runs body(chunk, thread) for chunks 0, 2, 4, ... at once, then 1, 3, 5, ... at once, on up
/// to `threads` OpenMP threads (see work_split.h: chunks of one colour touch disjoint data).
/// `thread` is in [0, threads), for per-thread scratch. The body must not throw.
template <typename Body>
void forEachColouredChunk(int chunks, int threads, Body&& body)
{
#pragma omp parallel num_threads(threads)
  {
    const int thread = omp_get_thread_num();
    for (int colour = 0; colour < 2; ++colour)
    {
      const int of_colour = (chunks - colour + 1) / 2;
#pragma omp for schedule(static)
      for (int k = 0; k < of_colour; ++k)
        body(2 * k + colour, thread);
      // the implicit barrier of the loop: every chunk of this colour is done
    }
  }
}
}  // namespace ice_ridge_dem
