// The drive modes of a driven run (drive.h, driven_run.h): the compliant body's free decay against
// the closed form and its energy ledger, the command mode's watchdog, refusals, end stop and
// replay, checkpoints of both, and the drive section of a config, in process (the schedule runs
// and a replay through the real `ridge_dem`: test/cli/test_drive_cli.cpp).
#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/config/command_file.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/structure_config.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/drive.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "ice_ridge_dem/engine/structure.h"
#include "test_support.h"

namespace ice_ridge_dem
{
namespace
{

/// A monopile-like first mode: 200 t of modal mass at 1 Hz, 2 % of critical damping.
DriveSettings compliantOnCommand(double frequency_hz = 1.0, double damping_ratio = 0.02)
{
  DriveSettings d;
  d.mode = DriveMode::Compliant;
  d.support = SupportDrive::Command;
  d.mass_kg = 2e5;
  d.stiffness_npm = d.mass_kg * std::pow(2.0 * kPi * frequency_hz, 2);
  d.damping_ratio = damping_ratio;
  d.command_timeout_s = 1e3;
  return d;
}

/// What a free decay shows: its damped period from the zero crossings and its logarithmic
/// decrement from the peaks (each located by a parabola through the three samples about it).
struct Decay
{
  double period_s = 0.0;
  double log_decrement = 0.0;
  int cycles = 0;
};

Decay measureDecay(const std::vector<double>& t, const std::vector<double>& x)
{
  std::vector<double> upward, peaks;
  for (std::size_t k = 1; k + 1 < x.size(); ++k)
  {
    if (x[k - 1] < 0.0 && x[k] >= 0.0)
      upward.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-x[k - 1]) / (x[k] - x[k - 1]));
    if (x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0)
    {
      const double a = x[k - 1], b = x[k], c = x[k + 1];
      const double offset = 0.5 * (a - c) / (a - 2.0 * b + c);
      peaks.push_back(b - 0.25 * (a - c) * offset);
    }
  }
  Decay d;
  if (upward.size() < 3 || peaks.size() < 3)
    return d;
  d.cycles = static_cast<int>(std::min(upward.size(), peaks.size())) - 1;
  d.period_s = (upward.back() - upward.front()) / static_cast<double>(upward.size() - 1);
  d.log_decrement = std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  return d;
}

/// The closed forms of a viscously damped oscillator: T_d = 2 pi / (omega_n sqrt(1 - zeta^2)),
/// delta = 2 pi zeta / sqrt(1 - zeta^2).
void expectClosedForm(const Decay& decay, const DriveSettings& d)
{
  const double omega_n = std::sqrt(d.stiffness_npm / d.mass_kg), zeta = d.damping_ratio;
  const double period_s = 2.0 * kPi / (omega_n * std::sqrt(1.0 - zeta * zeta));
  const double delta = 2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta);
  ASSERT_GE(decay.cycles, 4);
  // The integrator resolves the period and the decrement to about 1e-6 at these steps (measured:
  // 1.000200 s and 0.125689 for zeta 0.02, each the closed form to its six digits); 1e-4 leaves
  // room for the parabolic location of the crossings and the peaks, no more.
  EXPECT_NEAR(decay.period_s, period_s, 1e-4 * period_s);
  EXPECT_NEAR(decay.log_decrement, delta, 1e-4 * delta);
  std::printf("free decay: period %.6f s (closed form %.6f), log decrement %.6f (closed form %.6f), %d cycles\n",
              decay.period_s, period_s, decay.log_decrement, delta, decay.cycles);
}

/// A DriveMotion stepped without a world: the body moves by dt times the velocity it asks for,
/// under `load(u)`; returns the times and relative displacements.
template <typename Load>
void integrate(DriveMotion& drive, double dt, int steps, const Load& load, std::vector<double>* t = nullptr,
               std::vector<double>* relative = nullptr)
{
  double u = drive.bodyDisplacementM(), time = 0.0;
  for (int k = 0; k < steps; ++k)
  {
    const double v = drive.velocityForStep(time, dt, load(u));
    u += dt * v;
    time += dt;
    drive.afterStep(dt, u, load(u));
    if (t)
    {
      t->push_back(time);
      relative->push_back(drive.bodyDisplacementM() - drive.supportDisplacementM());
    }
  }
}
}  // namespace

TEST(CompliantDrive, AFreeDecayHasTheClosedFormsDampedPeriodAndLogDecrement)
{
  for (const double zeta : { 0.0, 0.02, 0.1 })
  {
    SCOPED_TRACE("damping ratio " + std::to_string(zeta));
    const DriveSettings d = compliantOnCommand(1.0, zeta);
    DriveMotion drive(d, 0.0, 10.0);
    // The support moves 0.3 s at 5 cm/s, then stands: the body swings about it freely.
    drive.command(0.0, 0.05);
    const double dt = 5e-4;
    const auto none = [](double) { return 0.0; };
    integrate(drive, dt, 600, none);
    drive.command(0.3, 0.0);
    std::vector<double> t, x;
    integrate(drive, dt, 16000, none, &t, &x);
    EXPECT_NEAR(drive.supportDisplacementM(), 0.05 * 600 * dt, 1e-15);
    if (zeta == 0.0)
    {
      const Decay decay = measureDecay(t, x);
      const double period_s = 2.0 * kPi / std::sqrt(d.stiffness_npm / d.mass_kg);
      EXPECT_NEAR(decay.period_s, period_s, 1e-4 * period_s);
      EXPECT_NEAR(decay.log_decrement, 0.0, 1e-4);  // undamped: no decay
    }
    else
      expectClosedForm(measureDecay(t, x), d);
  }
}

TEST(CompliantDrive, TheBodysLedgerBalancesToTheIntegratorsOrder)
{
  // The support moves at 3 cm/s on schedule; the body meets an elastic 'ice' of 1e8 N/m from
  // 1 cm on, which pushes back against the travel: work flows in from the support and out to the
  // load, the dashpot dissipates. Velocity Verlet keeps energy to O((omega dt)^2), omega the
  // stiffest frequency (the ice's, sqrt(1e8 / 2e5) = 22 rad/s): the ledger must balance to that
  // order, and halving the step must quarter its error.
  DriveSettings d = compliantOnCommand(1.0, 0.05);
  d.support = SupportDrive::Schedule;
  const auto ice = [](double u) { return u > 0.01 ? -1e8 * (u - 0.01) : 0.0; };
  double error[2] = { 0.0, 0.0 };
  for (int halving = 0; halving < 2; ++halving)
  {
    const double dt = 5e-4 / (1 << halving);
    DriveMotion drive(d, 0.03, 10.0);
    const double start_j = drive.energy().balanceJ();  // the body's kinetic energy at 3 cm/s
    EXPECT_NEAR(start_j, 0.5 * d.mass_kg * 0.03 * 0.03, 1e-9);
    integrate(drive, dt, 20000 << halving, ice);
    const DriveEnergy& e = drive.energy();
    EXPECT_GT(e.support_work_j, 100.0);
    EXPECT_LT(e.load_work_j, -10.0);
    EXPECT_GT(e.damping_dissipated_j, 1.0);
    const double scale = std::abs(e.support_work_j) + std::abs(e.load_work_j);
    const double omega_dt = std::sqrt(1e8 / d.mass_kg) * dt;
    error[halving] = std::abs(e.balanceJ() - start_j) / scale;
    EXPECT_LT(error[halving], 10.0 * omega_dt * omega_dt) << "dt " << dt;
  }
  EXPECT_NEAR(error[0] / error[1], 4.0, 1.0) << error[0] << " then " << error[1];
}

TEST(CommandDrive, ACommandTakesEffectAtTheNextStepAndTheWatchdogHoldsTheBody)
{
  DriveSettings d;
  d.mode = DriveMode::Command;
  d.command_timeout_s = 0.5;
  DriveMotion drive(d, 0.03, 1.0);
  const double dt = 1.0 / 16.0;  // exact in binary: the times below are too
  double u = 0.0, t = 0.0;
  const auto step = [&] {
    const double v = drive.velocityForStep(t, dt, 0.0);
    u += dt * v;
    t += dt;
    drive.afterStep(dt, u, 0.0);
    return v;
  };
  EXPECT_EQ(step(), 0.0);  // no command yet: it holds still
  EXPECT_FALSE(drive.timedOut());
  EXPECT_FALSE(drive.command(t, 0.1));
  EXPECT_EQ(step(), 0.1);  // the next step
  // Still in force 0.5 s after the command, then held.
  int moving = 1;
  while (step() != 0.0)
    ++moving;
  EXPECT_EQ(moving, 9);  // the steps from t0 to t0 + 0.5 s, both included
  EXPECT_TRUE(drive.timedOut());
  EXPECT_EQ(drive.commandedVelocityMps(), 0.0);
  EXPECT_NEAR(u, 9 * 0.1 * dt, 1e-15);
  // A new command moves it again.
  EXPECT_FALSE(drive.command(t, 0.2));
  EXPECT_EQ(step(), 0.2);
  EXPECT_FALSE(drive.timedOut());
  ASSERT_EQ(drive.commandsTaken().size(), 2u);
  EXPECT_EQ(drive.commandsTaken()[1].velocity_mps, 0.2);
}

TEST(CommandDrive, ARefusedCommandChangesNothingAndAScheduleTakesNone)
{
  DriveSettings d;
  d.mode = DriveMode::Command;
  d.command_timeout_s = 0.5;
  DriveMotion drive(d, 0.03, 1.0);
  ASSERT_FALSE(drive.command(0.0, 0.05));
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : { std::nan(""), inf, -inf, 1.0 + 1e-9, -2.0 })
  {
    const auto refused = drive.command(0.4, bad);
    ASSERT_TRUE(refused) << bad;
    EXPECT_EQ(refused->rfind("velocity_mps: ", 0), 0u) << *refused;
    EXPECT_NE(refused->find("[-1, 1]"), std::string::npos) << *refused;
  }
  // The value as given, to its last digit (it read "1 is outside"), and NaN by name.
  EXPECT_EQ(*drive.command(0.4, 1.0000001),
            "velocity_mps: 1.0000001 is outside the allowed range [-1, 1]; the body keeps its last valid command");
  EXPECT_EQ(*drive.command(0.4, std::nan("")),
            "velocity_mps: NaN is not allowed (allowed range [-1, 1]); the body keeps its last valid command");
  EXPECT_EQ(drive.commandedVelocityMps(), 0.05);
  EXPECT_EQ(drive.commandsTaken().size(), 1u);
  // A refused command does not feed the watchdog: 0.5 s after the valid one, the body holds.
  EXPECT_EQ(drive.velocityForStep(0.45, 0.01, 0.0), 0.05);
  EXPECT_EQ(drive.velocityForStep(0.51, 0.01, 0.0), 0.0);

  DriveMotion schedule(DriveSettings(), 0.03, 1.0);
  const auto refused = schedule.command(0.0, 0.01);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("drive.mode is schedule"), std::string::npos) << *refused;
  EXPECT_EQ(schedule.velocityForStep(0.0, 0.01, 0.0), 0.03);
}

TEST(CommandDrive, TheStartIsAnEndStop)
{
  DriveSettings d;
  d.mode = DriveMode::Command;
  DriveMotion drive(d, 0.03, 1.0);
  const double dt = 0.01;
  ASSERT_FALSE(drive.command(0.0, -0.1));
  EXPECT_EQ(drive.velocityForStep(0.0, dt, 0.0), 0.0);  // at the start, backwards: held
  drive.afterStep(dt, 0.0, 0.0);
  ASSERT_FALSE(drive.command(0.01, 0.1));
  drive.velocityForStep(0.01, dt, 0.0);
  drive.afterStep(dt, 0.001, 0.0);
  ASSERT_FALSE(drive.command(0.02, -0.3));
  const double v = drive.velocityForStep(0.02, dt, 0.0);
  EXPECT_DOUBLE_EQ(v, -0.1);  // back exactly to the start, not past it
}

namespace
{
/// The structure scenario with one block far from the structure's path: no ice contact.
StructureSpec iceFreeStructure()
{
  StructureSpec spec;
  PunchSpec& k = spec.keel;
  k.geometry.domain_box = PlanBox{ 8.0, 4.0 };
  k.geometry.keel_thickness_m = 0.8;
  k.form_bonds = false;
  k.threads = 1;
  k.output_interval_s = 0.002;
  spec.diameter_m = 0.8;
  spec.start_x_m = -2.0;
  spec.travel_m = 2.0;
  return spec;
}

Keel oneFarBlock(const StructureSpec& spec)
{
  ParticleSpec p;
  p.radius_m = 0.3;
  p.position_m = Vec3(3.0, 1.5, layerUndersideZM(spec.keel) - 0.3);
  Keel keel;
  keel.blocks = { p };
  return keel;
}
}  // namespace

TEST(CompliantDrive, TheStructureWithoutIceContactDecaysAsTheClosedForm)
{
  StructureSpec spec = iceFreeStructure();
  DriveSettings& d = spec.keel.drive;
  d = compliantOnCommand(1.0, 0.02);
  d.replay = { { 0.0, 0.05 }, { 0.3, 0.0 } };
  DrivenRun run = makeStructureRun(spec, oneFarBlock(spec));
  const double dt = run.world().timeStepS();
  const int steps = static_cast<int>(std::ceil(8.0 / dt));
  for (int k = 0; k < steps; ++k)
    run.step();
  std::vector<double> t, x;
  for (const DrivenSample& s : run.history())
    if (s.time_s > 0.5)
    {
      t.push_back(s.time_s);
      x.push_back(s.relative_displacement_m);
    }
  expectClosedForm(measureDecay(t, x), d);
  EXPECT_EQ(run.forceN(), 0.0);  // no contact: a free decay
  EXPECT_NEAR(run.drive().supportDisplacementM(), 0.05 * 0.3, 0.05 * dt + 1e-12);
  // The structure (the world's wall) is where the drive put it: its support and the stretch.
  EXPECT_EQ(run.displacementM(), run.drive().bodyDisplacementM());
}

TEST(CommandDrive, AReplayedRunFollowsTheIntegralOfItsCommandsWithinAStepsTravel)
{
  StructureSpec spec = iceFreeStructure();
  spec.keel.drive.mode = DriveMode::Command;
  spec.keel.drive.command_timeout_s = 0.2;
  // A profile with a reversal and a pause: forward, faster, back, then commands stop.
  spec.keel.drive.replay = { { 0.0, 0.05 }, { 0.1, 0.1 }, { 0.15, 0.1 }, { 0.25, -0.02 }, { 0.4, 0.0 } };
  DrivenRun run = makeStructureRun(spec, oneFarBlock(spec));
  const double dt = run.world().timeStepS();
  // The integral of the commands at time t: each from the first step starting at or after its time.
  const auto integral = [&](double t) {
    double x = 0.0;
    const auto& r = spec.keel.drive.replay;
    for (std::size_t k = 0; k < r.size(); ++k)
    {
      const double from = std::ceil(r[k].time_s / dt - 1e-9) * dt;
      const double to = k + 1 < r.size() ? std::ceil(r[k + 1].time_s / dt - 1e-9) * dt : from + 0.2 + dt;
      x += r[k].velocity_mps * std::max(0.0, std::min(t, to) - from);
    }
    return x;
  };
  while (!run.finished())
    run.step();
  for (const DrivenSample& s : run.history())
    EXPECT_NEAR(s.displacement_m, integral(s.time_s), 0.1 * dt + 1e-12) << "t = " << s.time_s;
  // The replay ended when its last command had been taken (at most a step after 0.4 s) and the
  // watchdog held the body (the step that starts more than 0.2 s after it, and that step).
  EXPECT_GT(run.world().timeS(), 0.4 + 0.2);
  EXPECT_LT(run.world().timeS(), 0.4 + 0.2 + 3.0 * dt);
  EXPECT_EQ(run.drive().commandsTaken().size(), 5u);
}

TEST(DrivenRuns, ACheckpointOfACommandedOrCompliantRunGoesOnBitwise)
{
  for (const DriveMode mode : { DriveMode::Command, DriveMode::Compliant })
  {
    SCOPED_TRACE(driveModeName(mode));
    StructureSpec spec = iceFreeStructure();
    spec.keel.form_bonds = true;  // bonded to the layer: the structure pushes it on, it does not fly off
    // A block just ahead of the structure: the load is not zero.
    Keel keel = oneFarBlock(spec);
    keel.blocks[0].position_m = Vec3(spec.start_x_m + 0.4 + 0.3 + 0.002, 0.0, layerUndersideZM(spec.keel) - 0.3);
    DriveSettings& d = spec.keel.drive;
    if (mode == DriveMode::Command)
    {
      d.mode = DriveMode::Command;
      d.command_timeout_s = 1.0;
      d.replay = { { 0.0, 0.05 }, { 0.05, 0.08 } };
    }
    else
    {
      d = compliantOnCommand(1.0, 0.02);
      d.support = SupportDrive::Schedule;
      spec.velocity_mps = 0.05;
    }
    DrivenRun original = makeStructureRun(spec, keel);
    for (int k = 0; k < 150; ++k)
      original.step();
    StateWriter out;
    original.saveState(out);
    DrivenRun resumed = makeStructureRun(spec, keel);
    StateReader in(out.bytes().data(), out.bytes().size());
    resumed.loadState(in);
    EXPECT_TRUE(in.atEnd());
    double largest_n = 0.0;
    for (int k = 0; k < 300; ++k)
    {
      original.step();
      resumed.step();
      ASSERT_EQ(resumed.forceN(), original.forceN()) << k;
      ASSERT_EQ(resumed.displacementM(), original.displacementM()) << k;
      ASSERT_EQ(resumed.velocityMps(), original.velocityMps()) << k;
      largest_n = std::max(largest_n, original.forceN());
    }
    EXPECT_GT(largest_n, 1.0);  // the structure pushed the block: not a comparison of zeros
    EXPECT_EQ(resumed.drive().commandsTaken().size(), original.drive().commandsTaken().size());
    // A state of other replayed commands is refused.
    StructureSpec other = spec;
    other.keel.drive.replay.push_back({ 9.0, 0.0 });
    if (mode == DriveMode::Command)
    {
      DrivenRun wrong = makeStructureRun(other, keel);
      StateReader again(out.bytes().data(), out.bytes().size());
      EXPECT_THROW(wrong.loadState(again), StateError);
    }
  }
}

namespace
{
std::string configError(const std::string& file, const std::vector<std::string>& overrides)
{
  try
  {
    loadPunchFile(file, overrides);
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  return "accepted";
}
}  // namespace

TEST(DriveConfig, TheSectionIsReadStrictlyAndEchoed)
{
  const std::string quick = std::string(RIDGE_CONFIG_DIR) + "/punch_quick.yaml";
  EXPECT_EQ(loadPunchFile(quick).spec.drive.mode, DriveMode::Schedule);  // no section: the schedule
  const PunchConfig compliant = loadPunchFile(
      quick, { "drive.mode=compliant", "drive.mass_kg=2e5", "drive.stiffness_npm=7.9e6", "drive.damping_ratio=0.02" });
  EXPECT_EQ(compliant.spec.drive.mode, DriveMode::Compliant);
  EXPECT_EQ(compliant.spec.drive.support, SupportDrive::Schedule);
  EXPECT_EQ(compliant.spec.drive.stiffness_npm, 7.9e6);
  const YAML::Node echo = punchConfigToYaml(compliant);
  EXPECT_EQ(echo["drive"]["mode"].as<std::string>(), "compliant");
  EXPECT_EQ(echo["drive"]["damping_ratio"].as<double>(), 0.02);
  EXPECT_FALSE(echo["drive"]["command_file"]);

  const std::pair<std::vector<std::string>, std::string> bad[] = {
    { { "drive.mode=velocity" }, "drive.mode: 'velocity' is not one of schedule | command | compliant" },
    { { "drive.mass_kg=1" }, "drive.mass_kg: applies only to drive.mode: compliant (drive.mode is schedule)" },
    { { "drive.mode=command", "drive.mass_kg=1" }, "drive.mass_kg: applies only to drive.mode: compliant" },
    { { "drive.command_timeout_s=1" }, "drive.command_timeout_s: applies only when commands move the body" },
    { { "drive.mode=command", "drive.command_timeout_s=0" }, "drive.command_timeout_s: 0 is outside the allowed range (0, 3600]" },
    { { "drive.mode=command", "drive.command_timout_s=1" }, "drive.command_timout_s" },
    { { "drive.mode=compliant", "drive.stiffness_npm=1e6" }, "drive.mass_kg: missing required key" },
    { { "drive.mode=compliant", "drive.mass_kg=2e5", "drive.stiffness_npm=-1" }, "drive.stiffness_npm: -1 is outside" },
    { { "drive.mode=compliant", "drive.mass_kg=2e5", "drive.stiffness_npm=1e6", "drive.damping_ratio=.nan" },
      "drive.damping_ratio: NaN is not allowed" },
    { { "drive.mode=compliant", "drive.mass_kg=10", "drive.stiffness_npm=1e9" }, "too fast for a step of up to" },
    { { "drive.mode=compliant", "drive.mass_kg=2e5", "drive.stiffness_npm=1e6", "drive.support=rigid" },
      "drive.support: 'rigid' is not one of schedule | command" },
    { { "drive.mode=command", "drive.command_file=/nonexistent.csv" }, "drive.command_file: cannot read command file /nonexistent.csv: no such file" },
    { { "drive.mode=command", "drive.command_file=/dev/zero" }, "not a regular file" },
  };
  for (const auto& [overrides, expected] : bad)
  {
    const std::string what = configError(quick, overrides);
    EXPECT_NE(what.find(expected), std::string::npos) << what << "\n  expected: " << expected;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(DriveConfig, ACommandFileIsCheckedLineByLineAndReadsBackToTheBit)
{
  const auto error = [](const std::string& text) {
    const std::string path = test::writeTempFile("commands.csv", text);
    try
    {
      readCommandCsv(path, 1.0);
    }
    catch (const std::runtime_error& e)
    {
      const std::string what = e.what();
      return what.substr(what.find(": line") + 2);
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error("time_s,velocity_mps\n0,0.01\n0.5,-0.02\n"), "accepted");
  EXPECT_EQ(error("time,velocity\n"), "line 1: expected the header time_s,velocity_mps");
  EXPECT_EQ(error("time_s,velocity_mps\n0,0.01\n0.5"), "line 3: the file ends inside a line (truncated?): every row ends with a newline");
  EXPECT_EQ(error("time_s,velocity_mps\n0,x\n"), "line 2: expected two numbers time_s,velocity_mps, found '0,x'");
  EXPECT_EQ(error("time_s,velocity_mps\n0,0.1,2\n"), "line 2: expected two numbers time_s,velocity_mps, found '0,0.1,2'");
  EXPECT_EQ(error("time_s,velocity_mps\n1,0.1\n0.5,0.1\n"), "line 3: time_s goes back (the rows must be in order of time)");
  EXPECT_EQ(error("time_s,velocity_mps\n-1,0.1\n"), "line 2: time_s must be a finite number >= 0");
  EXPECT_EQ(error("time_s,velocity_mps\n0,1.5\n"), "line 2: velocity_mps: 1.5 is outside the allowed range [-1, 1]");
  EXPECT_EQ(error("time_s,velocity_mps\n0,nan\n"), "line 2: velocity_mps: NaN is not allowed (allowed range [-1, 1])");
  EXPECT_EQ(error("time_s,velocity_mps\n0,-inf\n"), "line 2: velocity_mps: -inf is outside the allowed range [-1, 1]");
  // What the node logs reads back to the same doubles.
  const std::vector<VelocityCommand> commands{ { 5.14e-4 * 7, 1.0 / 3.0 }, { 0.1 + 0.2, -2.0 / 7.0 } };
  const std::string path = test::writeTempFile("roundtrip.csv", "");
  std::FILE* out = std::fopen(path.c_str(), "w");
  writeCommandCsv(out, commands);
  std::fclose(out);
  const std::vector<VelocityCommand> back = readCommandCsv(path, 1.0);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
  {
    EXPECT_EQ(back[k].time_s, commands[k].time_s);
    EXPECT_EQ(back[k].velocity_mps, commands[k].velocity_mps);
  }
}
}  // namespace ice_ridge_dem
