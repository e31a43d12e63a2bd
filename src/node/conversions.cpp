#include "conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ice_ridge_dem/config/material_config.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "names.h"

namespace ice_ridge_dem::node
{
std_msgs::Header headerOf(const ros::Time& stamp, const std::string& frame)
{
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = frame;
  return header;
}

geometry_msgs::Quaternion yawQuaternion(double yaw_rad)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw_rad);
  q.w = std::cos(0.5 * yaw_rad);
  return q;
}

std::optional<std::string> checkBondParams(const BondParams& p)
{
  const BondRanges r = BondRanges::paper();
  if (auto e = outsideRange("normal_stiffness_npm3", p.normal_stiffness_npm3, r.normal_stiffness_npm3))
    return e;
  if (auto e = outsideRange("shear_factor", p.shear_factor, r.shear_factor))
    return e;
  if (auto e = outsideRange("strength_pa", p.strength_pa, r.strength_pa))
    return e;
  if (auto e = outsideRange("disk_scale", p.disk_scale, r.disk_scale))
    return e;
  return outsideRange("dissipation_distance_m", p.dissipation_distance_m, r.dissipation_distance_m);
}

bool bondFieldsDiffer(const BondParams& a, const BondParams& b)
{
  return a.normal_stiffness_npm3 != b.normal_stiffness_npm3 || a.shear_factor != b.shear_factor ||
         a.strength_pa != b.strength_pa || a.disk_scale != b.disk_scale ||
         a.dissipation_distance_m != b.dissipation_distance_m;
}

BodyTopics bodyTopics(Scenario scenario)
{
  if (scenario == Scenario::Structure)
    return { names::kStructureLoad, names::kStructureForce, names::kStructureFrame, -1.0 };
  return { names::kIndenterForce, names::kIndenterWrench, names::kIndenterFrame, 1.0 };
}

std::optional<IndenterForce> loadMessage(const DrivenSample& sample, const ros::Time& stamp, const std::string& frame,
                                         uint32_t run_id, Phase phase)
{
  if (!std::isfinite(sample.force_n) || !std::isfinite(sample.peak_since_last_n) ||
      !std::isfinite(sample.displacement_m) || !std::isfinite(sample.velocity_mps))
    return std::nullopt;
  IndenterForce msg;
  msg.header = headerOf(stamp, frame);
  msg.run_id = run_id;
  msg.phase = phaseName(phase);
  msg.displacement_m = sample.displacement_m;
  msg.velocity_mps = sample.velocity_mps;
  msg.force_n = sample.force_n;
  msg.peak_force_n = sample.peak_since_last_n;
  msg.bonds_broken = sample.bonds.broken;
  return msg;
}

std::optional<geometry_msgs::WrenchStamped> wrenchMessage(const std_msgs::Header& header, const Vec3& force_n,
                                                          const Vec3& torque_nm)
{
  if (!force_n.allFinite() || !torque_nm.allFinite())
    return std::nullopt;
  geometry_msgs::WrenchStamped wrench;
  wrench.header = header;
  wrench.wrench.force.x = force_n.x();
  wrench.wrench.force.y = force_n.y();
  wrench.wrench.force.z = force_n.z();
  wrench.wrench.torque.x = torque_nm.x();
  wrench.wrench.torque.y = torque_nm.y();
  wrench.wrench.torque.z = torque_nm.z();
  return wrench;
}

std::optional<geometry_msgs::WrenchStamped> bodyWrenchMessage(const DrivenRun& run, const std_msgs::Header& header,
                                                              double sign)
{
  return wrenchMessage(header, sign * run.loadN(), sign * run.loadTorqueNm());
}

BondState bondStateMessage(const World& world, const ros::Time& stamp, std::size_t broken_before)
{
  const BondCounts counts = world.bondCounts();
  BondState bonds;
  bonds.header.stamp = stamp;
  bonds.intact = counts.intact;
  bonds.softening = counts.softening;
  bonds.broken = counts.broken;
  bonds.broken_since_last = counts.broken >= broken_before ? counts.broken - broken_before : 0;
  double max_damage = 0.0;
  for (const BondTable* table : { &world.pairBonds(), &world.wallBonds() })
    for (double d : table->damage)
      max_damage = std::max(max_damage, d);
  bonds.max_utilisation = max_damage;
  return bonds;
}

namespace
{
/// parent to child at `stamp`, the identity until set.
geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent, const std::string& child)
{
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.rotation.w = 1.0;
  return tf;
}
}  // namespace

geometry_msgs::TransformStamped bodyTransform(const Vec3& position_m, const ros::Time& stamp,
                                              const std::string& world_frame, const std::string& body_frame)
{
  geometry_msgs::TransformStamped tf = transform(stamp, world_frame, body_frame);
  tf.transform.translation.x = position_m.x();
  tf.transform.translation.y = position_m.y();
  tf.transform.translation.z = position_m.z();
  return tf;
}

SimStatus statusMessage(const EngineSnapshot& snapshot, Phase phase, const std::string& message, uint32_t run_id,
                        double real_time_factor, double target_real_time_factor)
{
  SimStatus s;
  s.header.stamp = ros::Time(snapshot.clock_s);
  s.phase = phaseName(phase);
  s.message = message;
  s.run_id = run_id;
  s.sim_time_s = snapshot.sim_time_s;
  s.step = snapshot.step;
  s.time_step_s = snapshot.time_step_s;
  s.particle_count = snapshot.particle_count;
  s.bond_count = snapshot.bond_count;
  s.real_time_factor = std::isfinite(real_time_factor) ? real_time_factor : 0.0;
  s.target_real_time_factor = target_real_time_factor;
  return s;
}

void fillDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status, const EngineSnapshot& snapshot,
                     Phase phase, const std::string& message, double real_time_factor,
                     double target_real_time_factor, double wall_s_per_step)
{
  using diagnostic_msgs::DiagnosticStatus;
  const double rtf = std::isfinite(real_time_factor) ? real_time_factor : 0.0;
  if (phase == Phase::Failed)
    status.summary(DiagnosticStatus::ERROR, "the run went unstable: " + message);
  else if (phase == Phase::Running && target_real_time_factor > 0.0 && rtf < 0.8 * target_real_time_factor)
    status.summaryf(DiagnosticStatus::WARN, "running at %.3g x real time, below the target %.3g", rtf,
                    target_real_time_factor);
  else
    status.summary(DiagnosticStatus::OK, std::string(phaseName(phase)) + (message.empty() ? "" : ": " + message));
  status.add("phase", phaseName(phase));
  status.add("message", message);
  status.add("real_time_factor", rtf);
  status.add("target_real_time_factor", target_real_time_factor);
  status.add("wall_s_per_step", std::isfinite(wall_s_per_step) ? wall_s_per_step : 0.0);
  status.add("sim_time_s", snapshot.sim_time_s);
  status.add("step", snapshot.step);
  status.add("time_step_s", snapshot.time_step_s);
  status.add("particle_count", snapshot.particle_count);
  status.add("bond_count", snapshot.bond_count);
}

geometry_msgs::TransformStamped sectionTransform(const Section& section, const ros::Time& stamp,
                                                 const std::string& world_frame, const std::string& section_frame)
{
  geometry_msgs::TransformStamped tf = transform(stamp, world_frame, section_frame);
  tf.transform.rotation = yawQuaternion(section.yawRad());
  return tf;
}
}  // namespace ice_ridge_dem::node
