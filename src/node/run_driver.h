#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/engine/driven_run.h"
#include "node_checkpoint.h"
#include "phase_machine.h"
#include "section.h"
#include "snapshot.h"
#include "vtk_output.h"

/// The node's run driver: the engine thread and everything it does between two steps, without
/// ROS (tested without a master, test/node/test_run_driver.cpp). The ROS layer (sim_node.h) hands
/// it commands and hears from it through a RunListener.
namespace ice_ridge_dem::node
{
/// A command to the engine thread, from a service, the action or dynamic_reconfigure. Each is
/// checked and carried out between two steps, in the order they came, and answered.
struct DriverCommand
{
  enum class Kind
  {
    Start,           ///< a run on the ready keel: velocity_mps and travel_m (0 keeps the config's)
    Stop,
    Pause,
    Resume,
    Reset,           ///< a new keel from the config and seed
    SetParams,       ///< bonds (the keel bonded anew now) and/or motion of the next run
    SaveCheckpoint,  ///< to DriverOptions::checkpoint_file
    Step,            ///< lockstep: steps or duration_s of a paused run (or of a new run on a ready keel), then paused
  };
  Kind kind = Kind::Start;
  double velocity_mps = 0.0, travel_m = 0.0;  ///< Start (0 keeps the config's), SetParams with set_motion
  bool replace = false;  ///< Start: a run under way is stopped first (a new ~punch goal)
  /// Start: the ~punch goal the run answers (0: none), returned in its RunOutcome. Stop: stop
  /// only the run of this goal (0: whichever runs).
  uint64_t goal = 0;
  std::optional<BondParams> bonds;  ///< SetParams: the new bonds, if any
  bool set_motion = false;          ///< SetParams: velocity_mps and travel_m are the next run's
  MotionNames motion_names;         ///< SetParams: how the request names velocity and travel
  /// SetParams: why the request's values are invalid (checked by the caller; "" valid). The phase
  /// is checked first, so that a call at the wrong time says so whatever its values.
  std::string invalid;
  uint64_t steps = 0;    ///< Step: this many, or
  double duration_s = 0.0;  ///< Step: as many as reach this span of simulated time
  std::optional<double> drive_velocity_mps;  ///< Step: a drive command taken before the first step
  std::string reason;    ///< Stop: why (the status message)
  /// SetParams: when set (e.g. "dynamic_reconfigure"), the status message tells of the change or
  /// of its refusal under this name, for callers that get no answer of their own.
  std::string report_as;
};

/// The engine thread's answer to a command.
struct DriverReply
{
  bool success = false;
  std::string message;
  uint32_t run_id = 0;
  double sim_time_s = 0.0, force_n = 0.0, displacement_m = 0.0;
  uint64_t step = 0;
};

/// How a run ended (done, stopped or failed).
struct RunOutcome
{
  uint32_t run_id = 0;
  uint64_t goal = 0;  ///< the ~punch goal that started it (0: none)
  Phase phase = Phase::Stopped;
  std::string message;
  double peak_force_n = 0.0, displacement_at_peak_m = 0.0;
  std::string failure_mode;  ///< continuous | critical | minimal ("" for a structure run)
  uint32_t bonds_broken = 0;
  bool replaced = false;     ///< stopped by a Start with `replace` (a new ~punch goal): preempted
};

/// The driver's news, on the engine thread between two steps. An implementation must not wait
/// for anything the engine thread might be waiting for (a service answer), nor call back into
/// the driver's commands.
class RunListener
{
public:
  virtual ~RunListener() = default;
  /// The clock moved on by ~clock_interval_s of simulated time (packing included).
  virtual void onClock(double clock_s) = 0;
  /// The run to come changed (a keel packed, bonds set, a run started): its seed, keel and
  /// resolved config as YAML (run_info).
  virtual void onRunInfo(const std::string& yaml) = 0;
  /// A run started (or was taken over from a checkpoint while under way).
  virtual void onRunStarted(uint32_t run_id) = 0;
  /// The run took a sample (its history grew); `previous` is the sample before it (nullptr for
  /// the first). `clock_s` stamps it.
  virtual void onSample(const DrivenRun& run, const DrivenSample& sample, const DrivenSample* previous,
                        double clock_s, uint32_t run_id, Phase phase) = 0;
  /// A drive command was taken: in force from run time command.time_s.
  virtual void onCommandTaken(uint32_t run_id, const VelocityCommand& command) = 0;
  /// The run ended; its result.
  virtual void onRunEnded(const RunOutcome& outcome) = 0;
  /// Markers are due (markersDue was called): the world as it is now, with where its bonds broke;
  /// `run` is nullptr before the first keel; `serial` changes with every new run made.
  virtual void onMarkers(const DrivenRun* run, uint64_t serial, const std::vector<BondPlace>& broken,
                         double clock_s) = 0;
  /// A line for the log: `warning` false is information.
  virtual void onLog(bool warning, const std::string& line) = 0;
  /// The engine thread stopped on an internal error (its run ended as failed, its commands are
  /// refused from now on): the node should shut down.
  virtual void onFailed(const std::string& why) = 0;
};

struct DriverOptions
{
  double real_time_factor = 0.0;  ///< 0: as fast as possible; r > 0: at most r s simulated per s of wall time
  double clock_interval_s = 0.01; ///< simulated time between onClock calls
  bool autostart = false;         ///< start a run as soon as a keel is ready
  std::string checkpoint_file;    ///< SaveCheckpoint writes here ("": refused)
  std::string config_file;        ///< for run_info and messages
  /// ParaView output while serving: each run's VTK series in VTK_DIR/run<N>/ (vtk_output.h), its
  /// run.pvd rewritten with every set, so that a ParaView reload sees the run so far ("": none).
  std::string vtk_dir;
  double vtk_interval_s = 0.0;    ///< simulated time between sets (0: every output sample)
};

/// Why `factor` cannot pace a run (~real_time_factor, dynamic_reconfigure), or nothing: 0 (as
/// fast as possible) or in [1e-3, 1e6]. Slower than a thousandth of real time a run is still
/// running days later (the paper's punch: 33 s of simulated time in 9 hours), which is a stop,
/// not a pace; 5e-324 was taken and held a run at step 1 for good.
std::optional<std::string> checkRealTimeFactor(double factor, const std::string& name);

/// The largest Step of one call: its steps, or the steps its duration_s takes.
constexpr uint64_t kMaxLockstepSteps = 1000000;

/// The engine thread of the node: packs keels, runs a driven run of either scenario (one type,
/// RunConfig::makeRun), paces it, takes commands from a queue between steps, saves and resumes
/// checkpoints, and steps a paused run on request (lockstep). Commands never wait for more than
/// a slice of steps (20 ms of wall time) or a step of the packing.
class RunDriver
{
public:
  /// `keel_file`: the blocks of the config's packing.file (empty: packed from the config and
  /// seed). `resume`: a run to go on with (from options.checkpoint_file) instead of packing.
  RunDriver(const DriverOptions& options, RunConfig config, KeelFile keel_file,
            std::unique_ptr<NodeCheckpoint> resume, RunListener& listener);
  ~RunDriver();
  RunDriver(const RunDriver&) = delete;
  RunDriver& operator=(const RunDriver&) = delete;

  /// Starts the engine thread.
  void start();
  /// Stops the engine thread (at the end of its step, or of the packing's current step) and
  /// joins it; queued commands are answered "the node is shutting down". Idempotent.
  void stop();
  /// True when the engine thread ended on an internal error (reported through onLog).
  bool failed() const { return failed_; }

  /// Hands `command` to the engine thread and waits for its answer, at most `timeout` (then the
  /// command is withdrawn if it was not begun, and the answer says so).
  DriverReply call(const DriverCommand& command, std::chrono::milliseconds timeout = std::chrono::seconds(60));
  /// The same without waiting: the answer comes through the future.
  std::future<DriverReply> submit(const DriverCommand& command);
  /// A drive command (~drive/command, m/s along the drive axis): the latest one is taken at the
  /// next step; a refused one is logged once a run.
  void driveCommand(double velocity_mps);
  /// Asks for onMarkers at the next chance.
  void markersDue();
  /// Paces the run to `factor` from now on (0: as fast as possible); checked by the caller
  /// (checkRealTimeFactor). Takes effect within a slice, in any phase.
  void setRealTimeFactor(double factor);
  double realTimeFactor() const { return real_time_factor_; }
  /// The status message from now on (until a phase change or an answer sets another): what the
  /// node decided itself, as a dynamic_reconfigure pace taken or refused.
  void setMessage(const std::string& message);

  /// What the status reports, without waiting for the engine.
  struct Status
  {
    EngineSnapshot snapshot;
    Phase phase = Phase::Packing;
    std::string message;
    uint32_t run_id = 0;
    BondParams bonds;                       ///< the next run's
    double velocity_mps = 0.0, travel_m = 0.0;  ///< the next run's
    uint64_t commands_refused = 0;          ///< drive commands refused in this run
  };
  Status status() const;
  /// The config in force (the next run's values).
  RunConfig config() const;

private:
  struct Pending
  {
    uint64_t id = 0;
    DriverCommand command;
    std::promise<DriverReply> reply;
  };
  std::future<DriverReply> submit(const DriverCommand& command, uint64_t& id);

  void engineLoop();
  void turn();
  /// Serves the queued commands in order; `steps_too` false leaves a Step at the front (and what
  /// follows it) for the next turn, so that no ~step runs inside another step.
  void serveQueue(bool steps_too = true);
  DriverReply serve(const DriverCommand& command);
  DriverReply start(const DriverCommand& command, bool paused = false);
  DriverReply setParams(const DriverCommand& command);
  DriverReply stepLockstep(const DriverCommand& command);
  DriverReply saveCheckpoint();
  void prepareKeel();
  void adoptCheckpoint(NodeCheckpoint& checkpoint);
  void makeRun();
  void publishRunInfo();
  void advance();
  void pace();
  /// One step of the run with everything around it (the pending drive command, samples, clock,
  /// the end of the run); false when the run ended.
  bool stepOnce();
  void takeDriveCommand();
  /// Tells the listener of the commands the run took since the last call.
  void logCommands();
  void endRun(bool replaced = false);
  /// The VTK series of a run that starts (or is resumed): its directory, and the sample times
  /// written so far (a resumed run's, by the interval rule over its history).
  void openVtkSeries(bool fresh);
  /// Writes the set of the run's latest sample when the interval says so (engine thread).
  void writeVtkSample(const DrivenSample& sample);
  void waitForWork(std::chrono::milliseconds timeout);
  void updateSnapshot();
  bool stopping() const { return shutdown_; }
  double clockS() const;
  /// Applies `event` to the phase; false and the reason when the phase machine refuses it.
  bool apply(PhaseEvent event, std::string* reason = nullptr);
  void setPhase(Phase phase, const std::string& message);
  DriverReply replyOf(bool success, const std::string& message) const;

  const DriverOptions options_;
  RunListener& listener_;
  const KeelFile keel_file_;

  mutable std::mutex mutex_;  ///< guards the queue and the shared state below
  std::condition_variable wake_;
  std::deque<Pending> queue_;
  uint64_t next_command_id_ = 1;
  RunConfig config_;  ///< the next run's values (shared: config() reads it)
  Phase phase_ = Phase::Packing;
  std::string message_;
  uint32_t run_id_ = 0;
  EngineSnapshot snapshot_;
  uint64_t commands_refused_ = 0;
  std::optional<double> drive_pending_;
  std::atomic<bool> work_{ false };  ///< a command or a drive command waits (checked every step)
  std::atomic<bool> shutdown_{ false }, markers_due_{ false }, failed_{ false };
  std::atomic<double> real_time_factor_{ 0.0 };
  std::atomic<bool> pace_reset_{ false };  ///< the factor changed: pacing starts afresh

  // Engine-thread state.
  std::unique_ptr<NodeCheckpoint> resume_;
  Keel keel_;
  RunConfig run_config_;  ///< the config of the current run
  std::unique_ptr<DrivenRun> run_;
  uint64_t run_goal_ = 0;
  uint64_t run_serial_ = 0;  ///< one per run made (the markers' cue that the world changed)
  bool run_active_ = false;  ///< a started run has not ended yet
  bool reset_pending_ = false, stepping_ = false, refusal_logged_ = false;
  double packing_time_s_ = 0.0;
  double clock_offset_s_ = 0.0;  ///< keeps the clock monotonic across packings and resets
  double next_clock_s_ = 0.0;
  std::size_t samples_published_ = 0;
  std::size_t commands_logged_ = 0;
  std::vector<BondPlace> break_places_;
  std::chrono::steady_clock::time_point pace_wall_ = std::chrono::steady_clock::now();
  double pace_sim_s_ = 0.0;
  std::unique_ptr<VtkSeries> vtk_;  ///< the current run's series, when options_.vtk_dir is set
  std::vector<double> vtk_times_s_;
  double next_vtk_s_ = 0.0;
  std::thread engine_;
};
}  // namespace ice_ridge_dem::node
