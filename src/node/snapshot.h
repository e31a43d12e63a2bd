#pragma once

#include <cstdint>
#include <optional>

#include "ice_ridge_dem/engine/body_forces.h"
#include "ice_ridge_dem/engine/drive.h"
#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem::node
{
/// What the status, the diagnostics and the markers report of the engine (copied under the
/// driver's lock after every slice of steps and every command).
struct EngineSnapshot
{
  double clock_s = 0.0;      ///< the node's clock (monotonic over packings, runs and resets)
  double sim_time_s = 0.0;   ///< of the current run (of the packing while packing)
  uint64_t step = 0;
  double time_step_s = 0.0;
  uint32_t particle_count = 0;
  uint32_t bond_count = 0;
  double displacement_m = 0.0;  ///< of the driven body along its axis
  double force_n = 0.0;         ///< its load against the travel
  uint32_t bonds_broken = 0;
  bool has_body = false;        ///< a run exists (not while the first keel is packed)
  Vec3 body_position_m = Vec3::Zero();  ///< where the driven body's reference point is (tf)
  Vec3 gravity_mps2 = Vec3::Zero();     ///< the run's world's (~get_physics_properties)
  std::optional<Water> water;
  DriveMode drive_mode = DriveMode::Schedule;
};

}  // namespace ice_ridge_dem::node
