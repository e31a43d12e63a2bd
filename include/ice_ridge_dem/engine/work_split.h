#pragma once

#include <cstddef>
#include <vector>

namespace ice_ridge_dem
{
/// The step's interactions are split into a fixed number of chunks of consecutive particles
/// (by index: the punch and the benchmark add the blocks in slabs along x, orderedInSlabs of
/// particles.h, so a chunk is a slab of the keel). A chunk evaluates the interactions whose
/// first particle (i of a pair i < j, the particle of a wall contact) is in its range, and adds
/// their loads straight onto the particles. Chunks of one colour run at the same time (the even
/// ones first; an odd chunk once its two even neighbours are done, parallel.h), so two chunks of
/// one colour must never touch a common particle: the end of chunk c + 1 is placed beyond every partner
/// j that chunk c - 1 reaches. A particle then receives its loads from at most one chunk per
/// colour, in an order fixed by the state alone: results are bitwise the same for any thread
/// count, and the chunk count (a setting, not the machine's) decides them.

/// Most chunks a step may be split into (a chunk costs a few microseconds of scheduling).
constexpr int kMaxWorkChunks = 256;

/// Cut points c_0 = 0 <= c_1 <= ... <= c_chunks = n of `chunks` chunks of the particles [0, n).
/// `cost[i]` is the modelled work of the interactions whose first particle is i, `reach[i]`
/// (>= i) the largest particle index they touch. Each chunk takes an equal share of the cost
/// still left, but ends no earlier than one past the reach of the chunk before the previous
/// one, so that same-colour chunks touch disjoint particles (see above). chunks >= 1.
std::vector<std::size_t> colouredChunkCuts(const std::vector<double>& cost, const std::vector<std::size_t>& reach,
                                           int chunks);

/// The particle chunks [first, last) whose loads are complete once interaction chunk c is done,
/// in a step of `chunks` chunks run in two colours: particle chunk q receives loads from chunks
/// q - 1 and q only (see above), and an odd chunk runs after its two even neighbours. So chunk 0 completes itself,
/// an odd chunk completes itself and the next, and an even chunk c > 0 completes none (its
/// particles wait for chunk c - 1 of the other colour, its next chunk for chunk c + 1). Every
/// particle chunk is completed by exactly one chunk, which runs no earlier than both its sources.
struct ChunkRange
{
  int first = 0, last = 0;
};
inline ChunkRange chunksCompletedBy(int c, int chunks)
{
  if (c == 0)
    return { 0, 1 };
  if (c % 2 == 1)
    return { c, c + 1 < chunks ? c + 2 : c + 1 };
  return { c, c };
}

/// Largest particle index the interactions of particles [begin, end) touch (begin - 1 if empty).
std::size_t chunkReach(const std::vector<std::size_t>& reach, std::size_t begin, std::size_t end);
}  // namespace ice_ridge_dem
