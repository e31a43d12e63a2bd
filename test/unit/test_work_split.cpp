// The interaction chunks of the step: same-colour chunks never share a particle, and the cost is
// shared out evenly where the reach allows it.
#include <atomic>
#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/work_split.h"

namespace ice_ridge_dem
{
namespace
{
void expectValidCuts(const std::vector<std::size_t>& cuts, const std::vector<std::size_t>& reach, int chunks)
{
  ASSERT_EQ(cuts.size(), static_cast<std::size_t>(chunks) + 1);
  EXPECT_EQ(cuts.front(), 0u);
  EXPECT_EQ(cuts.back(), reach.size());
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c)
    EXPECT_LE(cuts[c], cuts[c + 1]) << "cut " << c;
  // Chunk c touches particles [cuts[c], reach of its range]; chunk c + 2 starts at cuts[c + 2].
  for (std::size_t c = 0; c + 2 < cuts.size(); ++c)
    if (cuts[c + 1] > cuts[c])
    {
      EXPECT_LT(chunkReach(reach, cuts[c], cuts[c + 1]), cuts[c + 2]) << "chunks " << c << " and " << c + 2;
    }
}

TEST(WorkSplit, SameColourChunksNeverShareAParticle)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial)
  {
    const std::size_t n = 1 + rng() % 400;
    const int chunks = 1 + static_cast<int>(rng() % 40);
    const std::size_t spread = 1 + rng() % 60;  // often wider than a chunk
    std::vector<double> cost(n);
    std::vector<std::size_t> reach(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      cost[i] = static_cast<double>(rng() % 50);
      reach[i] = std::min(n - 1, i + rng() % spread);
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectValidCuts(colouredChunkCuts(cost, reach, chunks), reach, chunks);
  }
}

TEST(WorkSplit, EqualSharesWhereTheReachIsShort)
{
  const std::size_t n = 1600;
  std::vector<double> cost(n, 1.0);
  std::vector<std::size_t> reach(n);
  for (std::size_t i = 0; i < n; ++i)
    reach[i] = std::min(n - 1, i + 10);
  const std::vector<std::size_t> cuts = colouredChunkCuts(cost, reach, 16);
  for (std::size_t c = 0; c <= 16; ++c)
    EXPECT_EQ(cuts[c], 100 * c);
  // Costs weigh in: the heavy first half gets more chunks.
  for (std::size_t i = 0; i < n / 2; ++i)
    cost[i] = 3.0;
  const std::vector<std::size_t> weighted = colouredChunkCuts(cost, reach, 16);
  // Shares of 3200 / 16 = 200, each within one particle's cost (3) of the share left.
  for (std::size_t c = 0; c < 16; ++c)
  {
    double chunk_cost = 0.0;
    for (std::size_t i = weighted[c]; i < weighted[c + 1]; ++i)
      chunk_cost += cost[i];
    EXPECT_NEAR(chunk_cost, 200.0, 10.0) << "chunk " << c;
  }
  EXPECT_NEAR(static_cast<double>(weighted[12]), 800.0, 10.0);  // 12 of 16 shares in the 3x heavier half
}

TEST(WorkSplit, AFarReachPushesTheChunkAfterNext)
{
  std::vector<double> cost(10, 1.0);
  std::vector<std::size_t> reach{ 8, 1, 2, 3, 4, 5, 6, 7, 8, 9 };
  const std::vector<std::size_t> cuts = colouredChunkCuts(cost, reach, 5);
  // Chunk 0 is particle 0 (one share of 2 would be [0, 2)); it reaches particle 8, so chunk 2
  // starts at 9 at the earliest.
  EXPECT_EQ(cuts[1], 2u);
  EXPECT_GE(cuts[2 + 0 + 1], 9u);
  expectValidCuts(cuts, reach, 5);
}

TEST(WorkSplit, OneChunkAndNoParticles)
{
  EXPECT_EQ(colouredChunkCuts({ 1.0, 2.0 }, { 1, 1 }, 1), (std::vector<std::size_t>{ 0, 2 }));
  EXPECT_EQ(colouredChunkCuts({}, {}, 4), (std::vector<std::size_t>{ 0, 0, 0, 0, 0 }));
  EXPECT_THROW(colouredChunkCuts({ 1.0 }, { 0 }, 0), std::invalid_argument);
  EXPECT_THROW(colouredChunkCuts({ 1.0 }, { 0 }, kMaxWorkChunks + 1), std::invalid_argument);
}
TEST(WorkSplit, EveryParticleChunkIsCompletedOnceAfterBothOfItsSources)
{
  // Particle chunk q gets loads from interaction chunks q - 1 and q; even chunks run in the first
  // colour, odd ones in the second. The chunk that completes q must be one of them and the later.
  const auto colour = [](int c) { return c % 2; };
  for (int chunks = 1; chunks <= 40; ++chunks)
  {
    std::vector<int> completed_by(static_cast<std::size_t>(chunks), -1);
    for (int c = 0; c < chunks; ++c)
    {
      const ChunkRange done = chunksCompletedBy(c, chunks);
      EXPECT_LE(done.first, done.last);
      EXPECT_LE(done.last, chunks) << "chunk " << c << " of " << chunks;
      for (int q = done.first; q < done.last; ++q)
      {
        EXPECT_EQ(completed_by[q], -1) << "particle chunk " << q << " completed twice, " << chunks << " chunks";
        completed_by[q] = c;
      }
    }
    for (int q = 0; q < chunks; ++q)
    {
      const int c = completed_by[q];
      ASSERT_NE(c, -1) << "particle chunk " << q << " never completed, " << chunks << " chunks";
      EXPECT_TRUE(c == q || c == q - 1) << q;
      EXPECT_GE(colour(c), colour(q));  // runs no earlier than q itself
      if (q > 0)
      {
        EXPECT_GE(colour(c), colour(q - 1));  // nor than q - 1
      }
    }
  }
}

TEST(WorkSplit, AnOddChunkRunsAfterBothOfItsEvenNeighboursOnAnyThreadCount)
{
  // A clock ticks at every chunk's start and end; an odd chunk c must start after even chunks
  // c - 1 and c + 1 ended (they touch its data), and every chunk runs once per pass, over passes
  // that reuse one set of marks. The even chunks of the upper half are slow, so that a thread of
  // the lower half reaches its last odd chunk while its upper neighbour is still at work.
  ChunkMarks marks;
  for (int threads = 1; threads <= 4; ++threads)
    for (int chunks : { 1, 2, 3, 4, 5, 8, 16, 32, 33 })
      for (int pass = 0; pass < 3; ++pass)
      {
        std::atomic<int> clock{ 0 };
        std::vector<int> start(static_cast<std::size_t>(chunks), -1), end(static_cast<std::size_t>(chunks), -1);
        std::vector<std::atomic<int>> runs(static_cast<std::size_t>(chunks));
        forEachColouredChunk(chunks, threads, marks, [&](int c, int thread) {
          EXPECT_GE(thread, 0);
          EXPECT_LT(thread, threads);
          start[c] = clock++;
          ++runs[c];
          if (c % 2 == 0 && 2 * c >= chunks)
            std::this_thread::sleep_for(std::chrono::microseconds(500));
          end[c] = clock++;
        });
        for (int c = 0; c < chunks; ++c)
        {
          EXPECT_EQ(runs[c].load(), 1) << "chunk " << c << " of " << chunks << ", " << threads << " threads";
          if (c % 2 == 0)
            continue;
          EXPECT_GT(start[c], end[c - 1]) << "chunk " << c << " of " << chunks << ", " << threads << " threads";
          if (c + 1 < chunks)
          {
            EXPECT_GT(start[c], end[c + 1]) << "chunk " << c << " of " << chunks << ", " << threads << " threads";
          }
        }
      }
}
}  // namespace
}  // namespace ice_ridge_dem
