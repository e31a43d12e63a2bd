#include "ice_ridge_dem/engine/neighbor_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <omp.h>

namespace ice_ridge_dem
{
namespace
{
/// Fewest particles per thread worth a thread of its own in the queries (a team costs a few
/// microseconds to start).
constexpr std::size_t kParticlesPerQueryThread = 512;
}  // namespace

NeighborSearch::NeighborSearch(double skin_m) : skin_m_(skin_m) {}

bool NeighborSearch::needsRebuild(const ParticleStore& particles, double max_wall_travel_m) const
{
  return needsRebuild(particles.size(), maxDisplacementSqM2(particles, 0, particles.size()), max_wall_travel_m);
}

bool NeighborSearch::needsRebuild(std::size_t particle_count, double max_displacement_sq_m2,
                                  double max_wall_travel_m) const
{
  if (x_at_build_m_.size() != particle_count)
    return true;
  const double budget = 0.5 * skin_m_ - max_wall_travel_m;
  return budget <= 0.0 || max_displacement_sq_m2 > budget * budget;
}

double NeighborSearch::maxDisplacementSqM2(const ParticleStore& particles, std::size_t begin, std::size_t end) const
{
  if (x_at_build_m_.size() != particles.size())
    return std::numeric_limits<double>::infinity();
  double max_sq = 0.0;
  for (std::size_t i = begin; i < end; ++i)
    max_sq = std::max(max_sq, displacementSqM2(particles.x_m[i], x_at_build_m_[i]));
  return max_sq;
}

std::size_t NeighborSearch::firstNonFinitePosition(const ParticleStore& particles)
{
  return static_cast<std::size_t>(
      std::find_if(particles.x_m.begin(), particles.x_m.end(), [](const Vec3& x) { return !x.allFinite(); }) -
      particles.x_m.begin());
}

void NeighborSearch::proposePairs(const ParticleStore& particles, std::vector<ParticlePair>& pairs,
                                  bool include_kinematic_pairs, int threads)
{
  const std::size_t n = particles.size();
  if (const std::size_t bad = firstNonFinitePosition(particles); bad < n)
    throw std::invalid_argument("NeighborSearch::proposePairs: particle " + std::to_string(particles.id[bad]) +
                                " has a non-finite position, which has no cell");
  pairs.clear();
  x_at_build_m_ = particles.x_m;
  ++build_count_;
  if (n == 0)
    return;

  // The passes over the particles run on a team of the threads (minima and maxima, and
  // writes of one particle's own entries: the same on any team).
  const int team_size = std::max(1, std::min(threads, static_cast<int>(n / kParticlesPerQueryThread)));
  const Vec3* const x_m = particles.x_m.data();
  double lo_x = x_m[0].x(), lo_y = x_m[0].y(), lo_z = x_m[0].z(), hi_x = lo_x, hi_y = lo_y, hi_z = lo_z, r_max = 0.0;
#pragma omp parallel for num_threads(team_size) reduction(min : lo_x, lo_y, lo_z) reduction(max : hi_x, hi_y, hi_z, r_max)
  for (std::size_t i = 0; i < n; ++i)
  {
    lo_x = std::min(lo_x, x_m[i].x()), lo_y = std::min(lo_y, x_m[i].y()), lo_z = std::min(lo_z, x_m[i].z());
    hi_x = std::max(hi_x, x_m[i].x()), hi_y = std::max(hi_y, x_m[i].y()), hi_z = std::max(hi_z, x_m[i].z());
    r_max = std::max(r_max, particles.radius_m[i]);
  }
  const Vec3 lo(lo_x, lo_y, lo_z), hi(hi_x, hi_y, hi_z);
  // A cell is at least one interaction range wide, so neighbours lie in the 27 surrounding cells.
  // Enlarge cells when the particles are sparse in a big box, to bound the grid's memory.
  double cell = 2.0 * r_max + skin_m_;
  std::array<int, 3> dims{};
  for (;;)
  {
    for (int d = 0; d < 3; ++d)
      dims[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / cell)) + 1;
    const double cells = static_cast<double>(dims[0]) * dims[1] * dims[2];
    if (cells <= 8.0 * static_cast<double>(n) + 64.0)
      break;
    cell *= 1.5;
  }
  const int cell_count = dims[0] * dims[1] * dims[2];
  const auto coord = [&](const Vec3& x, int d) {
    return std::min(dims[d] - 1, static_cast<int>((x[d] - lo[d]) / cell));
  };

  // Counting sort of particles into cells (members of a cell in ascending index order).
  cell_of_particle_.resize(n);
  int* const cell_of = cell_of_particle_.data();
#pragma omp parallel for num_threads(team_size)
  for (std::size_t i = 0; i < n; ++i)
    cell_of[i] = (coord(x_m[i], 2) * dims[1] + coord(x_m[i], 1)) * dims[0] + coord(x_m[i], 0);
  cell_start_.assign(cell_count + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    ++cell_start_[cell_of[i] + 1];
  for (int c = 0; c < cell_count; ++c)
    cell_start_[c + 1] += cell_start_[c];
  cell_members_.resize(n);
  scratch_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    cell_members_[scratch_[cell_of_particle_[i]]++] = static_cast<int>(i);
  cell_member_data_.reset(new CellMember[n]);  // every entry written below
#pragma omp parallel for num_threads(team_size)
  for (std::size_t k = 0; k < n; ++k)
  {
    const auto j = static_cast<std::size_t>(cell_members_[k]);
    cell_member_data_[k] = { particles.x_m[j], particles.radius_m[j] };
  }

  // The queries, particle by particle: each thread takes a contiguous range of i and collects
  // its pairs apart; the ranges joined in order give the same list on any thread count.
  query_scratch_.resize(static_cast<std::size_t>(team_size));
  for (QueryScratch& scratch : query_scratch_)
    scratch.pairs.clear();  // a team smaller than asked for leaves the rest empty
#pragma omp parallel num_threads(team_size)
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    std::vector<ParticlePair>& found = query_scratch_[static_cast<std::size_t>(t)].pairs;
    std::vector<int>& near = query_scratch_[static_cast<std::size_t>(t)].near;
    const std::size_t first = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(team);
    const std::size_t last = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(team);
    // The arrays as local pointers and i's values as locals: the stores into `near` then force
    // no reload of them for every member.
    const int* const cell_start = cell_start_.data();
    const int* const members = cell_members_.data();
    const CellMember* const member_data = cell_member_data_.get();
    const std::uint8_t* const kinematic = particles.kinematic.data();
    const double skin = skin_m_;
    for (std::size_t i = first; i < last; ++i)
    {
      const Vec3 xi = particles.x_m[i];
      const double radius_i = particles.radius_m[i];
      const bool skip_kinematic = !include_kinematic_pairs && kinematic[i];
      const int cx = coord(xi, 0), cy = coord(xi, 1), cz = coord(xi, 2);
      near.clear();
      for (int z = std::max(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y)
          for (int x = std::max(0, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x)
          {
            // A cell's members ascend, so its partners j > i are its last ones: walked from the
            // end, the scan stops at the first j <= i (one branch per cell that can go either way,
            // not one per member; `near` is sorted below).
            const int c = (z * dims[1] + y) * dims[0] + x;
            for (int k = cell_start[c + 1] - 1; k >= cell_start[c]; --k)
            {
              const int j = members[k];
              if (j <= static_cast<int>(i))
                break;
              if (skip_kinematic && kinematic[j])
                continue;
              const CellMember& member = member_data[k];
              const double reach = radius_i + member.radius_m + skin;
              if ((member.x_m - xi).squaredNorm() < reach * reach)
                near.push_back(j);
            }
          }
      std::sort(near.begin(), near.end());
      for (int j : near)
        found.emplace_back(static_cast<int>(i), j);
    }
  }
  cell_member_data_.reset();
  std::size_t found = 0;
  for (const QueryScratch& scratch : query_scratch_)
    found += scratch.pairs.size();
  pairs.reserve(pairs.size() + found);
  for (QueryScratch& scratch : query_scratch_)
  {
    pairs.insert(pairs.end(), scratch.pairs.begin(), scratch.pairs.end());
    std::vector<ParticlePair>().swap(scratch.pairs);  // not kept between builds: memory the size of the list
  }
}
}  // namespace ice_ridge_dem
