#pragma once

#include <optional>
#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <visualization_msgs/MarkerArray.h>

#include "ice_ridge_dem/BondState.h"
#include "ice_ridge_dem/GetBondParams.h"
#include "ice_ridge_dem/IndenterForce.h"
#include "ice_ridge_dem/SetBondParams.h"
#include "ice_ridge_dem/SimStatus.h"
#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/structure.h"
#include "phase_machine.h"
#include "section.h"

/// The node's conversions between the engine and ROS messages: pure functions, tested without a
/// master (test/node/test_conversions.cpp).
namespace ice_ridge_dem::node
{
/// What the status reports of the engine (the engine thread copies it under the node's lock).
struct EngineSnapshot
{
  double clock_s = 0.0;      ///< the node's clock (monotonic over packings, runs and resets)
  double sim_time_s = 0.0;   ///< of the current run (of the packing while packing)
  uint64_t step = 0;
  double time_step_s = 0.0;
  uint32_t particle_count = 0;
  uint32_t bond_count = 0;
  double displacement_m = 0.0;  ///< of the indenter
  double force_n = 0.0;
  uint32_t bonds_broken = 0;
};

/// Checks bond parameters against the paper's ranges; returns the one-line reason of the first
/// bad field ("strength_pa: 2e+10 is outside [1000, 1e+09]"), or nothing when all are valid.
std::optional<std::string> checkBondParams(const BondParams& params);

/// The names of a punch's velocity and travel in a request (start_punch and the ~punch goal by
/// default; dynamic_reconfigure uses the config's names).
struct PunchMotionNames
{
  const char* velocity = "velocity_mps";
  const char* final_displacement = "final_displacement_m";
};
/// Checks the velocity and travel of a punch against the config's own ranges
/// (indenterVelocityRange: [1e-4, 1] m/s; finalDisplacementRange: (0, keel + layer]); the one-line
/// reason naming the field and the range, or nothing.
std::optional<std::string> checkPunchMotion(double velocity_mps, double final_displacement_m,
                                            const PunchGeometry& geometry, const PunchMotionNames& names = {});

/// Checks the velocity and travel of a structure run (start_punch's fields on a structure config)
/// against the structure config's own ranges: velocity in (0, 1] m/s, travel in (0, the room the
/// domain leaves ahead of the structure]; the reason naming the field, or nothing.
std::optional<std::string> checkStructureMotion(double velocity_mps, double travel_m, const StructureSpec& spec,
                                                const PunchMotionNames& names = {});

/// `base` with the request's five fields (not checked: checkBondParams does that).
BondParams bondParamsFromRequest(const SetBondParams::Request& request, BondParams base);
GetBondParams::Response bondParamsResponse(const BondParams& params);

/// The force sample of a run now; nothing when the force or the peak is not finite (NaN is never
/// published). `peak_since_last`: the largest force of every step since the previous sample.
std::optional<IndenterForce> forceMessage(const PunchRun& run, const ros::Time& stamp, const std::string& frame,
                                          uint32_t run_id, Phase phase, double peak_since_last);
/// A wrench of `force_n` and `torque_nm` in `header`; nothing when a component is not finite.
std::optional<geometry_msgs::WrenchStamped> wrenchMessage(const std_msgs::Header& header, const Vec3& force_n,
                                                          const Vec3& torque_nm);
/// The full load on the indenter, in the force message's header; nothing when a component is not
/// finite.
std::optional<geometry_msgs::WrenchStamped> wrenchMessage(const PunchRun& run, const std_msgs::Header& header);
/// The structure's load (~structure/force): the force and torque the structure puts on the keel,
/// the reaction of the blocks' loads on it, so that force.x is force.csv's horizontal_force_n,
/// positive along the travel (+x) once in contact, and force.z is minus its vertical_force_n.
/// Nothing when a component is not finite.
std::optional<geometry_msgs::WrenchStamped> structureWrenchMessage(const StructureRun& run,
                                                                   const std_msgs::Header& header);
/// The structure's load as a force sample (~structure/load, the punch's message type with the
/// structure's fields: displacement and velocity along +x, force_n = horizontal_force_n, positive
/// against the keel once in contact); nothing when the force or the peak is not finite.
std::optional<IndenterForce> structureLoadMessage(const StructureRun& run, const ros::Time& stamp,
                                                  const std::string& frame, uint32_t run_id, Phase phase,
                                                  double peak_since_last);
/// world_frame to structure_frame: the structure's axis where it is now, at the water line (z = 0).
geometry_msgs::TransformStamped structureTransform(const StructureRun& run, const ros::Time& stamp,
                                                   const std::string& world_frame, const std::string& structure_frame);

/// Bond counts now; `broken_before`: the broken count of the previous message.
BondState bondStateMessage(const World& world, const ros::Time& stamp, std::size_t broken_before);
/// world_frame to indenter_frame: the indenter's offset from where it started.
geometry_msgs::TransformStamped indenterTransform(const PunchRun& run, const ros::Time& stamp,
                                                  const std::string& world_frame, const std::string& indenter_frame);
/// The status message; a non-finite real-time factor is sent as 0.
SimStatus statusMessage(const EngineSnapshot& snapshot, Phase phase, const std::string& message, uint32_t run_id,
                        double real_time_factor, double target_real_time_factor);

/// The node's diagnostic status (diagnostic_updater): ERROR when the run failed (unstable), WARN
/// when paced (`target_real_time_factor` > 0) and running below 80 % of the target, OK otherwise;
/// the phase, message, real-time factors, wall time per step, time step and counts as values.
void fillDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status, const EngineSnapshot& snapshot,
                     Phase phase, const std::string& message, double real_time_factor,
                     double target_real_time_factor, double wall_s_per_step);

/// rviz markers of the whole world (~markers, the full 3-D view): the blocks as SPHERE_LISTs
/// binned by radius (namespace "particles"), the bonds as three LINE_LISTs ("bonds": green
/// intact, yellow softening, red broken where they broke, `broken` from appendBreakPlaces), the
/// geometry ("geometry") clipped to the domain: the consolidated layer as the ring it is, with
/// its hole, the indenter as a disk in it, the domain wall as an outline. A solid vertical cylinder
/// (the indenter, the structure of a structure run) is drawn where its axis is now.
visualization_msgs::MarkerArray worldMarkers(const World& world, const std::vector<BondPlace>& broken,
                                             const ros::Time& stamp, const std::string& frame, int radius_bins = 5);

/// rviz markers of the section (~section/markers, paper Figure 2 live): what lies in the slab
/// (both ends of a bond, the centre of a block): the blocks translucent ("section_blocks"), the
/// bonds as in worldMarkers ("section_bonds"), and the geometry's cut ("section_geometry"): the
/// layer either side of its hole, the indenter, the domain wall, as boxes the slab's width deep.
visualization_msgs::MarkerArray sectionMarkers(const World& world, const std::vector<BondPlace>& broken,
                                               const Section& section, const ros::Time& stamp,
                                               const std::string& frame, int radius_bins = 5);

/// world_frame to section_frame: the world turned about z so that the section's x axis lies
/// along the plane and its y axis across it (rviz looks at the section along +y of this frame).
geometry_msgs::TransformStamped sectionTransform(const Section& section, const ros::Time& stamp,
                                                 const std::string& world_frame, const std::string& section_frame);
}  // namespace ice_ridge_dem::node
