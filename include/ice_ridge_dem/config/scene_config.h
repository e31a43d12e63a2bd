#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ice_ridge_dem/engine/clumps.h"
#include "ice_ridge_dem/engine/particles.h"
#include "ice_ridge_dem/engine/walls.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// A scene file (docs/scenes.md), validated and resolved.
struct SceneConfig
{
  std::string file;                ///< where it was read, for errors found when building
  bool form_bonds = false;         ///< bond.create: touching
  double bond_gap_m = 0.0;
  BondParams bond;
  double time_step_bond_fraction = 0.5;  ///< default step: this fraction of the bonded bound
  bool accept_unstable_time_step = false;
  WorldSettings world;             ///< world.time_step_s resolved (explicit or default)
  bool time_step_explicit = false;
  double time_step_fraction = 0.2;  ///< of the Rayleigh step of the smallest particle
  double duration_s = 0.0;
  double output_interval_s = 0.0;
  std::vector<WallSpec> walls;
  std::vector<ParticleSpec> particles;
  std::vector<ClumpSpec> clumps;   ///< rigid clumps of spheres (clumps.h)
};

/// Most members a clump of a scene file may have.
constexpr std::size_t kMaxClumpMembers = 1000;
/// Largest |component| of a member's offset_m, m.
constexpr double kMaxClumpOffsetM = 100.0;

/// Two particles (indices into the list, first < second) that overlap too deeply to start from.
struct ParticleOverlap
{
  std::size_t first = 0, second = 0;
  double overlap_m = 0.0;
};
/// The first pair that overlaps by more than 10 % of the smaller radius (two kinematic bodies: at
/// all), or nothing. Such an overlap launches the particles at the first step.
/// `body` (optional, one entry a particle): pairs of one body (a clump's members) are left out.
std::optional<ParticleOverlap> findDeepOverlap(const std::vector<ParticleSpec>& particles,
                                               const std::vector<int>* body = nullptr);

/// Rejects a run of more than limits::kMaxRunSteps steps: `run_time_s` / `time_step_s`, named by
/// `key` (the run's length), with where the step came from in `time_step_origin`.
void checkStepCount(const std::string& file, const std::string& key, double run_time_s, double time_step_s,
                    const std::string& time_step_origin);

/// Reads and validates a scene file, with `overrides` ("key.path=value") applied first.
/// Throws ConfigError naming the file, the key and the allowed range.
SceneConfig loadSceneFile(const std::string& file, const std::vector<std::string>& overrides = {});

/// Builds the world a scene describes, forms its bonds, and settles the time step: the default
/// also respects the bonded stability bound; an explicit step above it is a ConfigError unless
/// accept_unstable_time_step is set (then `warning` receives a message).
World buildWorld(const SceneConfig& scene, std::string* warning = nullptr);
}  // namespace ice_ridge_dem
