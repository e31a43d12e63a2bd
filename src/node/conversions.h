#pragma once

#include <optional>
#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <std_msgs/Header.h>

#include "ice_ridge_dem/BondState.h"
#include "ice_ridge_dem/GetBondParams.h"
#include "ice_ridge_dem/IndenterForce.h"
#include "ice_ridge_dem/SetBondParams.h"
#include "ice_ridge_dem/SimStatus.h"
#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/driven_run.h"
#include "phase_machine.h"
#include "section.h"
#include "snapshot.h"

/// The node's conversions between the engine and ROS messages: pure functions, tested without a
/// master (test/node/test_conversions.cpp).
namespace ice_ridge_dem::node
{
/// A header of `stamp` in `frame`.
std_msgs::Header headerOf(const ros::Time& stamp, const std::string& frame);
/// The rotation by `yaw_rad` about z.
geometry_msgs::Quaternion yawQuaternion(double yaw_rad);

/// Checks bond parameters against the paper's ranges; returns the one-line reason of the first
/// bad field ("strength_pa: 2e+10 is outside [1000, 1e+09]"), or nothing when all are valid.
std::optional<std::string> checkBondParams(const BondParams& params);

/// `base` with the five bond fields a user may edit, from anything that has them by their config
/// names (SetBondParams::Request, RidgeSimConfig); not checked: checkBondParams does that.
template <typename Fields>
BondParams withBondFields(const Fields& f, BondParams base)
{
  base.normal_stiffness_npm3 = f.normal_stiffness_npm3;
  base.shear_factor = f.shear_factor;
  base.strength_pa = f.strength_pa;
  base.disk_scale = f.disk_scale;
  base.dissipation_distance_m = f.dissipation_distance_m;
  return base;
}
/// The five editable bond fields of `p` into `f` (GetBondParams::Response, RidgeSimConfig).
template <typename Fields>
void setBondFields(Fields& f, const BondParams& p)
{
  f.normal_stiffness_npm3 = p.normal_stiffness_npm3;
  f.shear_factor = p.shear_factor;
  f.strength_pa = p.strength_pa;
  f.disk_scale = p.disk_scale;
  f.dissipation_distance_m = p.dissipation_distance_m;
}
/// Whether the five editable fields differ.
bool bondFieldsDiffer(const BondParams& a, const BondParams& b);

/// How the node shows a scenario's driven body: its load topic (IndenterForce), its wrench topic
/// and frame, and the wrench's sign: the punch's `indenter/wrench` is the blocks' load on the
/// indenter, the structure's `structure/force` the force the structure puts on the keel (its
/// reaction), so that its x is force.csv's horizontal_force_n, positive along the travel.
struct BodyTopics
{
  const char* load_topic;
  const char* wrench_topic;
  const char* frame;
  double wrench_sign;
};
BodyTopics bodyTopics(Scenario scenario);

/// The load sample of a run (~indenter/force, ~structure/load): the body's displacement and
/// velocity along its axis, its load against the travel, the largest load of every step since the
/// previous sample; nothing when a load is not finite (NaN is never published).
std::optional<IndenterForce> loadMessage(const DrivenSample& sample, const ros::Time& stamp, const std::string& frame,
                                         uint32_t run_id, Phase phase);
/// A wrench of `force_n` and `torque_nm` in `header`; nothing when a component is not finite.
std::optional<geometry_msgs::WrenchStamped> wrenchMessage(const std_msgs::Header& header, const Vec3& force_n,
                                                          const Vec3& torque_nm);
/// The driven body's wrench now: `sign` times the blocks' force and torque on it (BodyTopics).
std::optional<geometry_msgs::WrenchStamped> bodyWrenchMessage(const DrivenRun& run, const std_msgs::Header& header,
                                                              double sign);
/// world_frame to body_frame: the driven body's reference point where it is now (the indenter's
/// offset from its start; the structure's axis at the water line).
geometry_msgs::TransformStamped bodyTransform(const Vec3& position_m, const ros::Time& stamp,
                                              const std::string& world_frame, const std::string& body_frame);

/// Bond counts now; `broken_before`: the broken count of the previous message.
BondState bondStateMessage(const World& world, const ros::Time& stamp, std::size_t broken_before);
/// The status message; a non-finite real-time factor is sent as 0.
SimStatus statusMessage(const EngineSnapshot& snapshot, Phase phase, const std::string& message, uint32_t run_id,
                        double real_time_factor, double target_real_time_factor);

/// The node's diagnostic status (diagnostic_updater): ERROR when the run failed (unstable), WARN
/// when paced (`target_real_time_factor` > 0) and running below 80 % of the target, OK otherwise;
/// the phase, message, real-time factors, wall time per step, time step and counts as values.
void fillDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status, const EngineSnapshot& snapshot,
                     Phase phase, const std::string& message, double real_time_factor,
                     double target_real_time_factor, double wall_s_per_step);

/// world_frame to section_frame: the world turned about z so that the section's x axis lies
/// along the plane and its y axis across it (rviz looks at the section along +y of this frame).
geometry_msgs::TransformStamped sectionTransform(const Section& section, const ros::Time& stamp,
                                                 const std::string& world_frame, const std::string& section_frame);
}  // namespace ice_ridge_dem::node
