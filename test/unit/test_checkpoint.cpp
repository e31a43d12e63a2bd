// Checkpoints of the engine: a World saved and loaded steps on bitwise as the original, every
// member of every table is saved, and a checkpoint file that is truncated, corrupt or of another
// format version is refused with the reason.
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "ice_ridge_dem/engine/world.h"
#include "ice_ridge_dem/engine/world_state.h"
#include "test_support.h"

namespace ice_ridge_dem
{
namespace
{
const BuoyantPackingSpec& packingSpec()
{
  static const BuoyantPackingSpec spec = [] {
    BuoyantPackingSpec s;
    s.count = 120;
    s.domain_radius_m = 2.5;
    s.seed = 5;
    return s;
  }();
  return spec;
}

const BuoyantPacking& packing()
{
  static const BuoyantPacking packed = packUnderLid(packingSpec());
  return packed;
}

/// A world that exercises every part of the state: weak bonds to particles and walls that fail
/// while a moving lid presses the packing down (damage, failures, contacts handed back, wall
/// loads and work), rebuilds, and a kinematic body on a velocity schedule.
std::unique_ptr<World> bondedWorld()
{
  WorldSettings s;
  s.water = Water();
  s.time_step_s = 1.2e-4;
  s.threads = 1;
  auto world = std::make_unique<World>(s);
  for (WallSpec wall : packingWalls(packingSpec(), s.particle_material))
  {
    wall.bonded = true;
    if (wall.name == "lid")
      wall.motion.initial_mps = Vec3(0.0, 0.0, -0.02);
    world->addWall(wall);
  }
  for (const ParticleSpec& p : orderedInSlabs(packing().particles))
    world->addParticle(p);
  ParticleSpec mover;
  mover.id = 100000;
  mover.radius_m = 0.3;
  mover.position_m = Vec3(0.0, 0.0, packingSpec().lid_z_m + 2.0);
  mover.kinematic = true;
  mover.velocity_mps = Vec3(0.1, 0.0, 0.0);
  mover.schedule.segments = { { 0.02, Vec3(0.0, 0.1, 0.0) }, { 0.05, Vec3(-0.1, 0.0, 0.0) } };
  world->addParticle(mover);
  BondParams bonds;
  bonds.strength_pa = 1e4;  // weak: some soften and fail as the lid comes down
  EXPECT_GT(world->formBonds(bonds, 0.01), 100u);
  return world;
}

using test::loadSavedState;
using test::savedState;

/// Steps `a` and `b` side by side and expects them bitwise equal in every saved value and in
/// what a run reports, after every step.
void expectSameSteps(World& a, World& b, int steps)
{
  for (int k = 0; k < steps; ++k)
  {
    a.step();
    b.step();
    ASSERT_EQ(a.particles().x_m, b.particles().x_m) << "step " << a.stepCount();
    ASSERT_EQ(a.particles().v_mps, b.particles().v_mps) << "step " << a.stepCount();
    ASSERT_EQ(a.particles().omega_radps, b.particles().omega_radps) << "step " << a.stepCount();
    ASSERT_EQ(a.wallForceN(0), b.wallForceN(0)) << "step " << a.stepCount();
    ASSERT_EQ(a.energy().balanceJ(), b.energy().balanceJ()) << "step " << a.stepCount();
    ASSERT_EQ(a.brokenBonds().size(), b.brokenBonds().size()) << "step " << a.stepCount();
  }
  EXPECT_EQ(savedState(a), savedState(b)) << "the whole state after " << steps << " steps";
  EXPECT_EQ(a.neighborSearch().buildCount(), b.neighborSearch().buildCount());
  EXPECT_EQ(a.chunkCuts(), b.chunkCuts());
  EXPECT_EQ(a.timeS(), b.timeS());
}

TEST(Checkpoint, AWorldLoadedMidRunStepsOnBitwiseAsTheOriginal)
{
  std::unique_ptr<World> a = bondedWorld();
  for (int k = 0; k < 400; ++k)
    a->step();
  const std::size_t broken_before = a->brokenBonds().size();
  EXPECT_GT(a->bondCounts().softening, 0u) << "softening bonds at the checkpoint: their damage is part of the state";
  const std::string state = savedState(*a);

  std::unique_ptr<World> b = bondedWorld();  // built as the run was, then loaded
  b->step();                                 // a World that has moved on is overwritten whole
  loadSavedState(*b, state);
  EXPECT_EQ(savedState(*b), state) << "a loaded state saves again to the same bytes";
  EXPECT_EQ(b->stepCount(), 400u);
  expectSameSteps(*a, *b, 300);
  EXPECT_GT(a->brokenBonds().size(), broken_before) << "bonds must fail after the checkpoint, or the test proves "
                                                      "little about the bond tables";
  EXPECT_GT(a->bondCounts().intact, 0u);
}

TEST(Checkpoint, AWorldSavedBeforeItsFirstStepStepsOnBitwise)
{
  std::unique_ptr<World> a = bondedWorld();
  const std::string state = savedState(*a);
  std::unique_ptr<World> b = bondedWorld();
  loadSavedState(*b, state);
  expectSameSteps(*a, *b, 100);
}

TEST(Checkpoint, ALoadedWorldStepsOnBitwiseOnAnyThreadCount)
{
  std::unique_ptr<World> a = bondedWorld();
  for (int k = 0; k < 200; ++k)
    a->step();
  const std::string state = savedState(*a);
  WorldSettings s = a->settings();
  s.threads = 2;
  World b(s);
  for (const WallSpec& wall : a->walls())
    b.addWall(wall);
  for (const std::size_t i : a->addedOrder())  // in the order the run added them: its ids and order
  {
    ParticleSpec p;
    p.id = a->particles().id[i];
    b.addParticle(p);
  }
  loadSavedState(b, state);
  expectSameSteps(*a, b, 100);
}

// Each table's list of columns in world_state.cpp (the BondTable's is its forEachColumn) must
// name every member of the table: a member added to a table and not to its list fails here.
// Every member is a std::vector, all of one size, so the count of members is the table's size
// over a vector's.
TEST(Checkpoint, EveryMemberOfEveryTableIsSaved)
{
  static_assert(sizeof(std::vector<int>) == sizeof(std::vector<Vec3>) &&
                    sizeof(std::vector<int>) == sizeof(std::vector<VelocitySchedule>),
                "vectors of every element type have one size");
  const std::size_t column = sizeof(std::vector<double>);
  const SavedColumnCounts counts = savedColumnCounts();
  EXPECT_EQ(sizeof(ParticleStore), counts.particles * column)
      << "ParticleStore has a member that forEachParticleColumn (world_state.cpp) does not save";
  EXPECT_EQ(sizeof(PairContacts), counts.pair_contacts * column)
      << "PairContacts has a member that forEachPairContactColumn (world_state.cpp) does not save";
  EXPECT_EQ(sizeof(WallContacts), counts.wall_contacts * column)
      << "WallContacts has a member that forEachWallContactColumn (world_state.cpp) does not save";
  EXPECT_EQ(sizeof(BondTable), counts.bonds * column)
      << "BondTable has a member that its forEachColumn (bond_table.cpp) does not list";
  EXPECT_EQ(sizeof(EnergyReport), counts.energy_terms * sizeof(double))
      << "EnergyReport has a term that forEachEnergyTerm (world_state.cpp) does not save";
}

/// What loading `state` into `world` is refused with, "" if it loads.
std::string loadRefusal(World& world, const std::string& state)
{
  StateReader in(state.data(), state.size());
  try
  {
    world.loadState(in);
  }
  catch (const StateError& e)
  {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, AStateIsRefusedByAWorldItDoesNotFit)
{
  std::unique_ptr<World> a = bondedWorld();
  a->step();
  const std::string state = savedState(*a);

  WorldSettings s = a->settings();
  World no_walls(s);
  for (std::size_t i = 0; i < a->particles().size(); ++i)
    no_walls.addParticle(ParticleSpec());
  const std::string no_walls_refusal = loadRefusal(no_walls, state);
  ASSERT_FALSE(no_walls_refusal.empty()) << "loaded into a world without walls";
  EXPECT_NE(no_walls_refusal.find("walls"), std::string::npos) << no_walls_refusal;

  // The same particles added in another order: another run (its outputs' order would differ).
  World other_order(s);
  for (const WallSpec& wall : a->walls())
    other_order.addWall(wall);
  for (auto i = a->addedOrder().rbegin(); i != a->addedOrder().rend(); ++i)
  {
    ParticleSpec p;
    p.id = a->particles().id[*i];
    other_order.addParticle(p);
  }
  const std::string order_refusal = loadRefusal(other_order, state);
  ASSERT_FALSE(order_refusal.empty()) << "loaded into a world that added its particles in another order";
  EXPECT_NE(order_refusal.find("its particle added at place 0 has id"), std::string::npos) << order_refusal;

  s.work_chunks = 8;
  World other_chunks(s);
  StateReader in2(state.data(), state.size());
  EXPECT_THROW(other_chunks.loadState(in2), StateError);

  // Cut short anywhere, the state is refused, never misread.
  for (std::size_t cut : { std::size_t{ 3 }, state.size() / 3, state.size() / 2, state.size() - 1 })
  {
    std::unique_ptr<World> b = bondedWorld();
    StateReader short_in(state.data(), cut);
    EXPECT_THROW(b->loadState(short_in), StateError) << "cut at " << cut;
  }
}

TEST(Checkpoint, AReaderRefusesATableOfOtherColumns)
{
  StateWriter out;
  out.columns(3);
  out.column(std::vector<double>{ 1.0, 2.0 });
  StateReader in(out.bytes().data(), out.bytes().size());
  try
  {
    in.columns("bond", 4);
    FAIL();
  }
  catch (const StateError& e)
  {
    EXPECT_STREQ(e.what(), "its bond table has 3 columns where this build has 4 (saved by another version of the engine)");
  }
  StateReader typed(out.bytes().data(), out.bytes().size());
  typed.columns("bond", 3);
  std::vector<int> ints;
  EXPECT_THROW(typed.column(ints, "bond"), StateError);  // doubles read as ints
}

std::string fileText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes)
{
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string refusal(const std::string& path)
{
  try
  {
    readCheckpointFile(path);
  }
  catch (const StateError& e)
  {
    return e.what();
  }
  return "";
}

TEST(CheckpointFile, RoundTripsAndRefusesTruncatedCorruptOrOtherVersions)
{
  const std::string dir = test::freshDirectory("checkpoint_file");
  const std::string path = dir + "/checkpoint.bin";
  std::string payload;
  for (int k = 0; k < 1000; ++k)
    payload += static_cast<char>(k * 7);
  writeCheckpointFile(path, payload);
  EXPECT_EQ(readCheckpointFile(path), payload);
  EXPECT_FALSE(std::ifstream(path + ".partial").good()) << "the temporary file is renamed into place";
  const std::string file = fileText(path);
  ASSERT_EQ(file.size(), payload.size() + 32);

  for (std::size_t cut : { std::size_t{ 0 }, std::size_t{ 5 }, std::size_t{ 20 }, std::size_t{ 32 }, file.size() - 1 })
  {
    writeBytes(path, file.substr(0, cut));
    EXPECT_EQ(refusal(path).rfind("truncated", 0), 0u) << "cut at " << cut << ": " << refusal(path);
  }
  std::string flipped = file;
  flipped[500] ^= 0x10;
  writeBytes(path, flipped);
  EXPECT_EQ(refusal(path), "corrupt: its checksum does not match its contents");
  writeBytes(path, file + "x");
  EXPECT_EQ(refusal(path).rfind("corrupt", 0), 0u) << refusal(path);
  std::string version = file;
  version[8] = static_cast<char>(kCheckpointFormatVersion + 1);
  writeBytes(path, version);
  EXPECT_EQ(refusal(path), "checkpoint format version " + std::to_string(kCheckpointFormatVersion + 1) +
                               ", this ridge_dem reads version " + std::to_string(kCheckpointFormatVersion) + " only");
  writeBytes(path, "time_s,displacement_m\n0,0\n");
  EXPECT_EQ(refusal(path), "not a ridge_dem checkpoint (no RIDGECKP header)");
  std::remove(path.c_str());
  EXPECT_EQ(refusal(path).rfind("cannot open it", 0), 0u) << refusal(path);
}

TEST(CheckpointFile, AFailedSaveKeepsTheLastGoodOneAndLeavesNoPartialFile)
{
  // A file size limit stands in for a full disk: a write past it fails with EFBIG (its signal
  // ignored). A failed save used to leave a 147 kB checkpoint.bin.partial behind.
  const std::string dir = test::freshDirectory("checkpoint_file_full");
  const std::string path = dir + "/checkpoint.bin";
  writeCheckpointFile(path, "the last good one");
  const std::string good = fileText(path);
  struct rlimit before {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  struct rlimit limit = before;
  limit.rlim_cur = 64 * 1024;
  void (*handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string message;
  try
  {
    writeCheckpointFile(path, std::string(1 << 20, 'x'));
  }
  catch (const std::runtime_error& e)
  {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, handler);
  EXPECT_EQ(message, "cannot write " + path + ".partial: File too large");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_EQ(fileText(path), good);
}
}  // namespace
}  // namespace ice_ridge_dem
