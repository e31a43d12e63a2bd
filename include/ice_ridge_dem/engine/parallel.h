#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>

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

/// The marks by which the chunks of one colour of forEachColouredChunk tell the other colour
/// that they are done: a pass number per chunk, each on its own cache line. Kept by the caller
/// between passes, so that a pass allocates nothing.
class ChunkMarks
{
public:
  /// Starts a pass over `chunks` chunks; returns its number.
  std::uint64_t begin(int chunks)
  {
    if (size_ < chunks)
    {
      marks_ = std::make_unique<Mark[]>(static_cast<std::size_t>(chunks));
      size_ = chunks;
      pass_ = 0;
    }
    return ++pass_;
  }
  void setDone(int c, std::uint64_t pass) { marks_[c].pass.store(pass, std::memory_order_release); }
  /// Waits until chunk c is done in `pass` (spinning a while, then yielding the core).
  void waitFor(int c, std::uint64_t pass) const
  {
    for (int spins = 0; marks_[c].pass.load(std::memory_order_acquire) != pass;)
      if (spins < 4000)
        ++spins;
      else
        std::this_thread::yield();
  }

private:
  struct alignas(64) Mark
  {
    std::atomic<std::uint64_t> pass{ 0 };
  };
  std::unique_ptr<Mark[]> marks_;
  int size_ = 0;
  std::uint64_t pass_ = 0;
};

/// Runs body(chunk, thread) for chunks 0, 2, 4, ... (colour 0), then 1, 3, 5, ... (colour 1), on
/// up to `threads` OpenMP threads (see work_split.h: chunks of one colour touch disjoint data,
/// chunk c only the data of chunks c - 1 and c + 1 besides its own). Each thread takes a
/// contiguous run of either colour, so that a thread keeps its part of the data. An odd chunk
/// waits for its two even neighbours only, not for every even chunk: a thread delayed on its
/// first chunks holds up only the neighbour of its range. `thread` is in [0, threads), for
/// per-thread scratch. The body must not throw.
template <typename Body>
void forEachColouredChunk(int chunks, int threads, ChunkMarks& marks, Body&& body)
{
  const std::uint64_t pass = marks.begin(chunks);
#pragma omp parallel num_threads(threads)
  {
    const int thread = omp_get_thread_num(), team = omp_get_num_threads();
    const int evens = (chunks + 1) / 2, odds = chunks / 2;
    for (int k = evens * thread / team; k < evens * (thread + 1) / team; ++k)
    {
      body(2 * k, thread);
      marks.setDone(2 * k, pass);
    }
    for (int k = odds * thread / team; k < odds * (thread + 1) / team; ++k)
    {
      const int c = 2 * k + 1;
      marks.waitFor(c - 1, pass);
      if (c + 1 < chunks)
        marks.waitFor(c + 1, pass);
      body(c, thread);
    }
  }
}
}  // namespace ice_ridge_dem
