#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "ice_ridge_dem/engine/particles.h"

namespace ice_ridge_dem
{
/// Index pair (i < j) of particles that may touch before the next rebuild.
using ParticlePair = std::pair<int, int>;

/// Cell list with a Verlet skin. It only proposes pairs: those whose surfaces are closer than the
/// skin. The list stays valid while no particle has moved more than half the skin since the build
/// (walls count their travel against the same budget).
class NeighborSearch
{
public:
  explicit NeighborSearch(double skin_m);

  double skinM() const { return skin_m_; }
  /// True when the last proposal may have missed a contact.
  bool needsRebuild(const ParticleStore& particles, double max_wall_travel_m) const;
  /// The same from the largest squared displacement since the build, found by the caller (over
  /// every particle, e.g. in the pass that moves them).
  bool needsRebuild(std::size_t particle_count, double max_displacement_sq_m2, double max_wall_travel_m) const;
  /// Largest squared displacement since the build of particles [begin, end), m^2 (infinite when
  /// the particle count changed since the build).
  double maxDisplacementSqM2(const ParticleStore& particles, std::size_t begin, std::size_t end) const;
  /// The rebuild test's measure of one particle: its squared displacement from where it stood at
  /// the build, m^2 (a pass that moves the particles takes its maximum for needsRebuild).
  static double displacementSqM2(const Vec3& x_m, const Vec3& x_at_build_m)
  {
    return (x_m - x_at_build_m).squaredNorm();
  }
  /// The positions at the build when they are of these `particle_count` particles, else null (no
  /// build yet, or particles added since: needsRebuild asks for a rebuild by itself then).
  const Vec3* positionsAtBuildFor(std::size_t particle_count) const
  {
    return x_at_build_m_.size() == particle_count ? x_at_build_m_.data() : nullptr;
  }
  /// The first particle whose position is not finite (particles.size() if none): it has no cell.
  static std::size_t firstNonFinitePosition(const ParticleStore& particles);
  /// Proposes all candidate pairs, sorted by (i, j), and records positions at the build. Pairs of
  /// two kinematic particles never touch dynamically and are left out unless asked for. The
  /// queries run on up to `threads` OpenMP threads; the list does not depend on their number.
  /// Throws std::invalid_argument, changing nothing, when a position is not finite.
  void proposePairs(const ParticleStore& particles, std::vector<ParticlePair>& pairs,
                    bool include_kinematic_pairs = false, int threads = 1);
  std::uint64_t buildCount() const { return build_count_; }
  /// Positions at the last build, m: with the build count, the whole state the rebuild test
  /// reads (the cells are scratch of proposePairs). For checkpoints.
  const std::vector<Vec3>& positionsAtBuildM() const { return x_at_build_m_; }
  /// Sets the state positionsAtBuildM() and buildCount() return (a checkpoint being loaded).
  void restoreBuild(std::vector<Vec3> x_at_build_m, std::uint64_t build_count)
  {
    x_at_build_m_ = std::move(x_at_build_m);
    build_count_ = build_count;
  }

private:
  double skin_m_;
  std::vector<Vec3> x_at_build_m_;
  std::vector<int> cell_of_particle_, cell_start_, cell_members_;
  std::vector<int> scratch_;
  /// Each cell member's position and radius in cell_members_' order, so that a query reads a
  /// cell's members contiguously (from its end, proposePairs) instead of gathering them from the
  /// particle columns. Formed at each build (left uninitialised until then) and freed after it.
  struct CellMember
  {
    Vec3 x_m;
    double radius_m;
  };
  std::unique_ptr<CellMember[]> cell_member_data_;
  /// One query thread's pairs (joined in thread order) and the partners of its current particle.
  struct alignas(64) QueryScratch
  {
    std::vector<ParticlePair> pairs;
    std::vector<int> near;
  };
  std::vector<QueryScratch> query_scratch_;
  std::uint64_t build_count_ = 0;
};
}  // namespace ice_ridge_dem
