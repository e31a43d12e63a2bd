#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ice_ridge_dem
{
class StateWriter;
class StateReader;

/// How the driven body of a run (the punch's indenter, the structure) moves along its axis.
enum class DriveMode
{
  Schedule,   ///< the constant velocity of the config to the end of its travel
  Command,    ///< the latest velocity command (a controller, or a replayed command file)
  Compliant,  ///< a mass-spring-damper whose support moves with the schedule or the commands
};
const char* driveModeName(DriveMode mode);

/// What moves the support of a compliant body.
enum class SupportDrive
{
  Schedule,
  Command,
};
const char* supportDriveName(SupportDrive support);

/// A velocity command: from run time `time_s` on, the body (or a compliant body's support)
/// moves at `velocity_mps` along its axis.
struct VelocityCommand
{
  double time_s = 0.0;
  double velocity_mps = 0.0;
};

/// The config's `drive:` section (docs/drive_modes.md).
struct DriveSettings
{
  DriveMode mode = DriveMode::Schedule;
  /// Command mode: with no command for this long (run time), the body holds still, as a
  /// cmd_vel watchdog stops a robot.
  double command_timeout_s = 0.5;
  /// |command| at most this, m/s; a faster one is refused (and the body keeps its last valid one).
  double max_command_speed_mps = 1.0;
  /// Commands to replay (drive.command_file), in order of time: each takes effect at the first
  /// step that starts at or after its time_s, as a command over ROS takes effect at the next step.
  std::vector<VelocityCommand> replay;
  double mass_kg = 1.0;        ///< compliant: the body's (modal) mass
  double stiffness_npm = 1.0;  ///< compliant: the spring to its support
  double damping_ratio = 0.0;  ///< compliant: zeta of the dashpot to its support, c = 2 zeta sqrt(k m)
  SupportDrive support = SupportDrive::Schedule;  ///< compliant: what moves the support
};

/// True when commands move the body or its support (mode command, or compliant on command).
bool takesCommands(const DriveSettings& settings);
/// Why a drive of these settings refuses a command of `velocity_mps` (the mode takes none, or it
/// is not finite or faster than max_command_speed_mps), or nothing when it takes it.
std::optional<std::string> checkDriveCommand(const DriveSettings& settings, double velocity_mps);

/// Undamped natural angular frequency sqrt(k / m) of a compliant body, rad/s.
double naturalAngularFrequencyRadps(const DriveSettings& settings);
/// Dashpot coefficient c = 2 zeta sqrt(k m) of a compliant body, N s/m.
double dampingCoefficientNspm(const DriveSettings& settings);

/// The energy of a compliant body and what flowed in and out of it since the start, J: the
/// body's kinetic energy and the spring's, plus the dashpot's dissipation, minus the work of the
/// ice load on the body and of the support on the spring and dashpot. balanceJ() stays at its
/// start value (to the integrator's accuracy).
struct DriveEnergy
{
  double kinetic_j = 0.0;
  double spring_j = 0.0;
  double damping_dissipated_j = 0.0;
  double load_work_j = 0.0;     ///< of the ice's load on the body
  double support_work_j = 0.0;  ///< of the support on the spring and dashpot

  double balanceJ() const { return kinetic_j + spring_j + damping_dissipated_j - load_work_j - support_work_j; }
};

/// The motion law of a driven body along its axis: where its support is, and how the body
/// follows it. Displacements and velocities are along the axis (the direction of travel), from
/// the body's start. The run calls velocityForStep before each step (the body then moves at that
/// velocity through the step's drift) and afterStep once the step's forces are known.
///
/// A compliant body is integrated by the world's own scheme, velocity Verlet with the same step:
/// the half kick before the drift with the load of the last evaluation, and the closing half
/// kick with the new load, its dashpot term taken implicitly at the end of the step (so that a
/// stiff dashpot cannot make it unstable); the spring and the load are symplectic.
class DriveMotion
{
public:
  /// `velocity_mps` and `travel_m`: the schedule's (the config's velocity and travel). Throws
  /// std::invalid_argument for settings a config reader would refuse.
  DriveMotion(const DriveSettings& settings, double velocity_mps, double travel_m);

  const DriveSettings& settings() const { return settings_; }
  DriveMode mode() const { return settings_.mode; }
  /// True when commands move the body or its support (command mode, or compliant on command).
  bool takesCommands() const;

  /// A velocity command at run time `time_s`, in effect from the next step. Nothing when taken;
  /// otherwise why not (the mode takes no commands, or the value is not finite or too fast), and
  /// the body keeps its last valid command.
  std::optional<std::string> command(double time_s, double velocity_mps);
  /// Before the step from `time_s` (of `time_step_s`): takes the replayed commands due, and
  /// returns the body's velocity for this step's drift. `load_n`: the ice's load on the body
  /// along its axis at the last force evaluation (a compliant body's half kick).
  double velocityForStep(double time_s, double time_step_s, double load_n);
  /// After the step: the body's displacement as the world moved it, and the ice's load on it
  /// along its axis at the new state.
  void afterStep(double time_step_s, double body_displacement_m, double load_n);

  /// How far the run has come towards its end: the body's travel (a compliant body's support's).
  double travelledM() const;
  double travelM() const { return travel_m_; }
  /// The run has ended: the body (the support of a compliant body) has travelled travel_m, or
  /// the commands of a replay have all been taken and the watchdog holds the body still.
  bool finished() const;
  double bodyDisplacementM() const { return body_displacement_m_; }
  double bodyVelocityMps() const { return body_velocity_mps_; }
  double supportDisplacementM() const { return support_displacement_m_; }
  double supportVelocityMps() const { return support_velocity_mps_; }
  /// The commanded velocity in force (0 before the first command and after the watchdog fired).
  double commandedVelocityMps() const { return commanded_mps_; }
  /// True when the watchdog holds the body still (no command for command_timeout_s).
  bool timedOut() const { return timed_out_; }
  const DriveEnergy& energy() const { return energy_; }
  /// The commands taken so far, at the run time each took effect: a command file that replays
  /// this run step for step.
  const std::vector<VelocityCommand>& commandsTaken() const { return taken_; }

  void saveState(StateWriter& out) const;
  /// Loads a saveState into a motion made from the same settings (its replay included). Throws
  /// StateError when the state does not fit.
  void loadState(StateReader& in);

private:
  /// The support's velocity for the step from `time_s`: the schedule's, or the command in force
  /// (zero once the watchdog fires); never back behind the start.
  double supportVelocityForStep(double time_s, double time_step_s);
  /// m a = -k (u - s) - c (w - v_s) + load
  double accelerationMps2(double load_n) const;
  void updateEnergy();

  DriveSettings settings_;
  double schedule_velocity_mps_ = 0.0;
  double travel_m_ = 0.0;
  double damping_nspm_ = 0.0;
  std::size_t next_replay_ = 0;
  double commanded_mps_ = 0.0;
  std::optional<double> last_command_s_;  ///< run time of the last command taken
  bool timed_out_ = false;
  double body_displacement_m_ = 0.0, body_velocity_mps_ = 0.0;
  double support_displacement_m_ = 0.0, support_velocity_mps_ = 0.0;
  double last_load_n_ = 0.0;
  DriveEnergy energy_;
  std::vector<VelocityCommand> taken_;
};
}  // namespace ice_ridge_dem
