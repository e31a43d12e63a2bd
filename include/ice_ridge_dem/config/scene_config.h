#pragma once

#include <string>
#include <vector>

#include "ice_ridge_dem/engine/particles.h"
#include "ice_ridge_dem/engine/walls.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// A scene file (interface.md, "Scene file"), validated and resolved.
struct SceneConfig
{
  WorldSettings world;             ///< world.time_step_s resolved (explicit or default)
  bool time_step_explicit = false;
  double time_step_fraction = 0.2;  ///< of the Rayleigh step of the smallest particle
  double duration_s = 0.0;
  double output_interval_s = 0.0;
  std::vector<WallSpec> walls;
  std::vector<ParticleSpec> particles;
};

/// Reads and validates a scene file, with `overrides` ("key.path=value") applied first.
/// Throws ConfigError naming the file, the key and the allowed range.
SceneConfig loadSceneFile(const std::string& file, const std::vector<std::string>& overrides = {});

/// Builds the world a scene describes.
World buildWorld(const SceneConfig& scene);
}  // namespace ice_ridge_dem
