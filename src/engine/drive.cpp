// The motion law of a driven body: schedule, command (with its watchdog) and compliant.
#include "ice_ridge_dem/engine/drive.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
namespace
{
/// The fingerprint of a replay: a checkpoint goes on only with the same commands.
std::uint64_t replayHash(const std::vector<VelocityCommand>& replay)
{
  return fnv1a64(reinterpret_cast<const char*>(replay.data()), replay.size() * sizeof(VelocityCommand));
}
}  // namespace

const char* driveModeName(DriveMode mode)
{
  switch (mode)
  {
    case DriveMode::Schedule:
      return "schedule";
    case DriveMode::Command:
      return "command";
    case DriveMode::Compliant:
      return "compliant";
  }
  return "unknown";
}

const char* supportDriveName(SupportDrive support)
{
  return support == SupportDrive::Command ? "command" : "schedule";
}

double naturalAngularFrequencyRadps(const DriveSettings& s)
{
  return std::sqrt(s.stiffness_npm / s.mass_kg);
}

double dampingCoefficientNspm(const DriveSettings& s)
{
  return 2.0 * s.damping_ratio * std::sqrt(s.stiffness_npm * s.mass_kg);
}

DriveMotion::DriveMotion(const DriveSettings& settings, double velocity_mps, double travel_m)
  : settings_(settings), schedule_velocity_mps_(velocity_mps), travel_m_(travel_m)
{
  if (settings_.mode == DriveMode::Compliant &&
      !(settings_.mass_kg > 0.0 && settings_.stiffness_npm > 0.0 && settings_.damping_ratio >= 0.0))
    throw std::invalid_argument("DriveMotion: a compliant body needs mass_kg > 0, stiffness_npm > 0, damping_ratio >= 0");
  if (!(settings_.command_timeout_s > 0.0))
    throw std::invalid_argument("DriveMotion: command_timeout_s must be > 0");
  if (settings_.mode == DriveMode::Compliant)
    damping_nspm_ = dampingCoefficientNspm(settings_);
  if (settings_.mode == DriveMode::Schedule || !takesCommands())
    support_velocity_mps_ = schedule_velocity_mps_;
  // The body moves with its support from the start (a compliant one without a transient).
  body_velocity_mps_ = support_velocity_mps_;
  if (settings_.mode == DriveMode::Compliant)
    updateEnergy();
}

bool takesCommands(const DriveSettings& s)
{
  return s.mode == DriveMode::Command || (s.mode == DriveMode::Compliant && s.support == SupportDrive::Command);
}

std::optional<std::string> checkDriveCommand(const DriveSettings& s, double velocity_mps)
{
  if (!takesCommands(s))
    return std::string("drive.mode is ") + driveModeName(s.mode) +
           (s.mode == DriveMode::Compliant ? " with drive.support: schedule" : "") +
           ": the body follows its schedule and takes no commands";
  if (!std::isfinite(velocity_mps) || std::abs(velocity_mps) > s.max_command_speed_mps)
  {
    // The value as given, to its last digit (1.0000001, not 1), and NaN by name.
    std::ostringstream range;
    range << "[" << -s.max_command_speed_mps << ", " << s.max_command_speed_mps << "]";
    const std::string keeps = "; the body keeps its last valid command";
    if (std::isnan(velocity_mps))
      return "velocity_mps: NaN is not allowed (allowed range " + range.str() + ")" + keeps;
    char given[32] = {};
    std::to_chars(given, given + sizeof given - 1, velocity_mps);
    return "velocity_mps: " + std::string(given) + " is outside the allowed range " + range.str() + keeps;
  }
  return std::nullopt;
}

bool DriveMotion::takesCommands() const
{
  return ice_ridge_dem::takesCommands(settings_);
}

std::optional<std::string> DriveMotion::command(double time_s, double velocity_mps)
{
  if (auto refused = checkDriveCommand(settings_, velocity_mps))
    return refused;
  commanded_mps_ = velocity_mps;
  last_command_s_ = time_s;
  timed_out_ = false;
  taken_.push_back({ time_s, velocity_mps });
  return std::nullopt;
}

double DriveMotion::supportVelocityForStep(double time_s, double time_step_s)
{
  if (!takesCommands())
    return schedule_velocity_mps_;
  if (!last_command_s_ || time_s - *last_command_s_ > settings_.command_timeout_s)
  {
    timed_out_ = last_command_s_.has_value();
    commanded_mps_ = 0.0;
    return 0.0;
  }
  // The start is an end stop: a command back past it brings the support to the start and holds it.
  if (support_displacement_m_ + time_step_s * commanded_mps_ < 0.0)
    return -support_displacement_m_ / time_step_s;
  return commanded_mps_;
}

double DriveMotion::accelerationMps2(double load_n) const
{
  const double spring_n = -settings_.stiffness_npm * (body_displacement_m_ - support_displacement_m_);
  const double dashpot_n = -damping_nspm_ * (body_velocity_mps_ - support_velocity_mps_);
  return (spring_n + dashpot_n + load_n) / settings_.mass_kg;
}

double DriveMotion::velocityForStep(double time_s, double time_step_s, double load_n)
{
  while (next_replay_ < settings_.replay.size() && settings_.replay[next_replay_].time_s <= time_s)
    command(time_s, settings_.replay[next_replay_++].velocity_mps);  // checked when the file was read
  if (settings_.mode != DriveMode::Compliant)
  {
    support_velocity_mps_ = supportVelocityForStep(time_s, time_step_s);
    return support_velocity_mps_;
  }
  // Velocity Verlet's first half kick, with the load and the support's velocity of the last
  // evaluation; then the support moves on at its velocity for this step.
  const double a = accelerationMps2(load_n);
  last_load_n_ = load_n;
  body_velocity_mps_ += 0.5 * time_step_s * a;
  support_velocity_mps_ = supportVelocityForStep(time_s, time_step_s);
  support_displacement_m_ += time_step_s * support_velocity_mps_;
  return body_velocity_mps_;
}

void DriveMotion::afterStep(double time_step_s, double body_displacement_m, double load_n)
{
  const double du = body_displacement_m - body_displacement_m_;
  if (settings_.mode != DriveMode::Compliant)
  {
    body_displacement_m_ = body_displacement_m;
    support_displacement_m_ = body_displacement_m;
    body_velocity_mps_ = support_velocity_mps_;
    return;
  }
  const double h = 0.5 * time_step_s, m = settings_.mass_kg, k = settings_.stiffness_npm, c = damping_nspm_;
  const double stretch_before_m = body_displacement_m_ - (support_displacement_m_ - time_step_s * support_velocity_mps_);
  body_displacement_m_ = body_displacement_m;
  const double stretch_m = body_displacement_m_ - support_displacement_m_;
  // The closing half kick, the dashpot at the end of the step (implicit):
  // w = w_half + h/m (-k stretch - c (w - v_s) + load)  solved for w.
  body_velocity_mps_ = (body_velocity_mps_ + h / m * (-k * stretch_m + c * support_velocity_mps_ + load_n)) /
                       (1.0 + h * c / m);
  // The ledger: the loads' work by the trapezoid over the step's travel, the dashpot's on the
  // mean relative velocity.
  const double ds = time_step_s * support_velocity_mps_;
  const double relative_mps = (du - ds) / time_step_s;
  energy_.load_work_j += 0.5 * (last_load_n_ + load_n) * du;
  energy_.support_work_j -= (0.5 * k * (stretch_before_m + stretch_m) + c * relative_mps) * ds;
  energy_.damping_dissipated_j += c * relative_mps * relative_mps * time_step_s;
  last_load_n_ = load_n;
  updateEnergy();
}

void DriveMotion::updateEnergy()
{
  const double stretch_m = body_displacement_m_ - support_displacement_m_;
  energy_.kinetic_j = 0.5 * settings_.mass_kg * body_velocity_mps_ * body_velocity_mps_;
  energy_.spring_j = 0.5 * settings_.stiffness_npm * stretch_m * stretch_m;
}

double DriveMotion::travelledM() const
{
  return settings_.mode == DriveMode::Compliant ? support_displacement_m_ : body_displacement_m_;
}

bool DriveMotion::finished() const
{
  const bool replay_over = !settings_.replay.empty() && next_replay_ == settings_.replay.size() && timed_out_;
  return travelledM() >= travel_m_ - 1e-12 || replay_over;
}

void DriveMotion::saveState(StateWriter& out) const
{
  out.u8(static_cast<std::uint8_t>(settings_.mode));
  out.u64(settings_.replay.size());
  out.u64(replayHash(settings_.replay));
  out.u64(next_replay_);
  out.f64(commanded_mps_);
  out.u8(last_command_s_ ? 1 : 0);
  out.f64(last_command_s_.value_or(0.0));
  out.u8(timed_out_ ? 1 : 0);
  out.f64(body_displacement_m_);
  out.f64(body_velocity_mps_);
  out.f64(support_displacement_m_);
  out.f64(support_velocity_mps_);
  out.f64(last_load_n_);
  out.f64(energy_.kinetic_j);
  out.f64(energy_.spring_j);
  out.f64(energy_.damping_dissipated_j);
  out.f64(energy_.load_work_j);
  out.f64(energy_.support_work_j);
  out.u64(taken_.size());
  for (const VelocityCommand& c : taken_)
  {
    out.f64(c.time_s);
    out.f64(c.velocity_mps);
  }
}

void DriveMotion::loadState(StateReader& in)
{
  if (in.u8("its drive") != static_cast<std::uint8_t>(settings_.mode))
    throw StateError("its drive mode is another than the config's");
  if (in.u64("its drive") != settings_.replay.size() || in.u64("its drive") != replayHash(settings_.replay))
    throw StateError("its drive.command_file held other commands than the file holds now");
  next_replay_ = in.u64("its drive");
  if (next_replay_ > settings_.replay.size())
    throw StateError("corrupt: its drive is past the end of its command file");
  commanded_mps_ = in.f64("its drive");
  const bool commanded = in.u8("its drive") != 0;
  const double last_s = in.f64("its drive");
  last_command_s_ = commanded ? std::optional<double>(last_s) : std::nullopt;
  timed_out_ = in.u8("its drive") != 0;
  body_displacement_m_ = in.f64("its drive");
  body_velocity_mps_ = in.f64("its drive");
  support_displacement_m_ = in.f64("its drive");
  support_velocity_mps_ = in.f64("its drive");
  last_load_n_ = in.f64("its drive");
  energy_.kinetic_j = in.f64("its drive");
  energy_.spring_j = in.f64("its drive");
  energy_.damping_dissipated_j = in.f64("its drive");
  energy_.load_work_j = in.f64("its drive");
  energy_.support_work_j = in.f64("its drive");
  const std::uint64_t taken = in.u64("its commands");
  if (taken > in.remaining() / 16)
    throw StateError("corrupt: it counts " + std::to_string(taken) + " commands");
  taken_.resize(taken);
  for (VelocityCommand& c : taken_)
  {
    c.time_s = in.f64("its commands");
    c.velocity_mps = in.f64("its commands");
  }
}
}  // namespace ice_ridge_dem
