// The node's checkpoints (node_checkpoint.h), without ROS: a saved run read back goes on bitwise as
// the original with the node's state as saved; other checkpoints and bad files are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "ice_ridge_dem/config/run_setup.h"
#include "ice_ridge_dem/config/structure_config.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "node_checkpoint.h"
#include "node_test_support.h"

using namespace ice_ridge_dem;
using namespace ice_ridge_dem::node;

namespace
{
/// The tiny test config's punch on a hand-made keel: a ring of blocks under the layer, bonded to
/// it, and one under the indenter, bonded to it and pushed down.
class NodeCheckpointTest : public ::testing::Test
{
protected:
  NodeCheckpointTest()
  {
    config_ = RunConfig(loadPunchFile(RIDGE_TEST_DATA "/punch_tiny.yaml", { "run.final_displacement_m=0.2" }));
    keel_ = describeKeel(config_.keel(), ringOfBlocks(config_.keel(), 8, 0.9, 0.25, true));
    path_ = "/tmp/ridge_node_checkpoint_" + std::to_string(getpid()) + ".bin";
  }
  ~NodeCheckpointTest() override
  {
    std::remove(path_.c_str());
  }

  RunConfig config_;
  Keel keel_;
  std::string path_;
};

/// A running run of `config` saved as the node saves it (its velocity and travel in the state)
/// and read back.
NodeCheckpoint savedAndReadBack(const RunConfig& config, const Keel& keel, const DrivenRun& run,
                                const std::string& name)
{
  NodeRunState state;
  state.phase = Phase::Running;
  state.run_id = 2;
  state.run_active = true;
  state.run_velocity_mps = config.velocityMps();
  state.run_travel_m = config.travelM();
  const std::string path = "/tmp/ridge_node_checkpoint_" + name + "_" + std::to_string(getpid()) + ".bin";
  writeCheckpointFile(path, nodeCheckpointPayload(config, keel, run, state));
  NodeCheckpoint cp = readNodeCheckpoint(path);
  std::remove(path.c_str());
  return cp;
}
}  // namespace

TEST_F(NodeCheckpointTest, ASavedRunGoesOnBitwiseWithTheNodesState)
{
  // The run was started at another velocity than the config's next one (dynamic_reconfigure).
  RunConfig run_config = config_;
  run_config.setMotion(0.05, config_.travelM());
  DrivenRun original = run_config.makeRun(keel_);
  ASSERT_GT(original.bondsFormed(), 0u);
  for (int s = 0; s < 40; ++s)
    original.step();
  NodeRunState state;
  state.phase = Phase::Paused;
  state.run_id = 7;
  state.run_active = true;
  state.clock_offset_s = 12.25;
  state.next_clock_s = 0.031;
  state.run_velocity_mps = run_config.velocityMps();
  state.run_travel_m = run_config.travelM();
  state.break_places = { { Vec3(1.0, 2.0, 3.0), Vec3(4.0, 5.0, 6.0) }, { Vec3(-1.0, 0.5, -2.0), Vec3(0.0, 0.0, 0.0) } };
  writeCheckpointFile(path_, nodeCheckpointPayload(config_, keel_, original, state));

  const NodeCheckpoint cp = readNodeCheckpoint(path_);
  EXPECT_EQ(cp.state.phase, Phase::Paused);
  EXPECT_EQ(cp.state.run_id, 7u);
  EXPECT_TRUE(cp.state.run_active);
  EXPECT_EQ(cp.state.clock_offset_s, 12.25);
  EXPECT_EQ(cp.state.next_clock_s, 0.031);
  ASSERT_EQ(cp.state.break_places.size(), 2u);
  EXPECT_EQ(cp.state.break_places[0].b_m, Vec3(4.0, 5.0, 6.0));
  EXPECT_EQ(cp.state.break_places[1].a_m, Vec3(-1.0, 0.5, -2.0));
  EXPECT_EQ(cp.config.velocityMps(), config_.velocityMps());  // the next run's
  EXPECT_EQ(cp.runConfig().velocityMps(), 0.05);              // this run's
  EXPECT_EQ(cp.keel.blocks.size(), keel_.blocks.size());
  ASSERT_TRUE(cp.run);
  EXPECT_EQ(cp.run->world().stepCount(), original.world().stepCount());
  for (int s = 0; s < 300; ++s)
  {
    original.step();
    cp.run->step();
    ASSERT_EQ(cp.run->forceN(), original.forceN()) << "step " << s;
    ASSERT_EQ(cp.run->displacementM(), original.displacementM()) << "step " << s;
  }
  EXPECT_EQ(cp.run->world().bondCounts().intact, original.world().bondCounts().intact);
  EXPECT_NE(original.forceN(), 0.0);  // the indenter pushes a block: the comparison is not of zeros
  ASSERT_EQ(cp.run->history().size(), original.history().size());
  EXPECT_EQ(cp.run->history().back().force_n, original.history().back().force_n);
}

TEST(NodeCheckpoint, AStructureRunIsSavedAndGoesOnBitwiseToo)
{
  const RunConfig config(loadStructureFile(RIDGE_CONFIG_DIR "/structure_quick.yaml", { "run.threads=1" }));
  const StructureSpec& spec = config.structure()->spec;
  // A ring of blocks under the layer, and one touching the structure's front, pushed along.
  std::vector<ParticleSpec> blocks = ringOfBlocks(config.keel(), 6, 0.6, 0.25);
  ParticleSpec front;
  front.id = 6;
  front.radius_m = 0.25;
  front.position_m = Vec3(spec.start_x_m + 0.5 * spec.diameter_m + 0.25 + 1e-3, 0.0, layerUndersideZM(config.keel()) - 0.25);
  blocks.push_back(front);
  const Keel keel = describeKeel(config.keel(), blocks);
  DrivenRun original = config.makeRun(keel);
  for (int s = 0; s < 200; ++s)
    original.step();
  const NodeCheckpoint cp = savedAndReadBack(config, keel, original, "structure");
  EXPECT_EQ(cp.config.scenario(), Scenario::Structure);
  ASSERT_TRUE(cp.run);
  for (int s = 0; s < 300; ++s)
  {
    original.step();
    cp.run->step();
    ASSERT_EQ(cp.run->forceN(), original.forceN()) << "step " << s;
  }
  EXPECT_GT(original.forceN(), 0.0);  // the structure pushes the block: not a comparison of zeros
  EXPECT_EQ(cp.run->meanForceN(), original.meanForceN());
}

TEST(NodeCheckpoint, AShortStructureRunsCheckpointReadsBack)
{
  // A run of 0.02 m, short of structure_quick.yaml's steady start (0.3 m): the node moves that start
  // to the travel's end and saves the config so; the config's reader refused it ("0.02 is outside
  // the allowed range [0, 0.02)"), so the checkpoint could not be loaded.
  RunConfig config(loadStructureFile(RIDGE_CONFIG_DIR "/structure_quick.yaml", { "run.threads=1" }));
  config.setMotion(0.03, 0.02);
  const Keel keel = describeKeel(config.keel(), ringOfBlocks(config.keel(), 6, 0.6, 0.25));
  DrivenRun original = config.makeRun(keel);
  for (int s = 0; s < 20; ++s)
    original.step();
  const NodeCheckpoint cp = savedAndReadBack(config, keel, original, "short");
  EXPECT_EQ(cp.runConfig().travelM(), 0.02);
  EXPECT_EQ(cp.runConfig().structure()->spec.steady_from_m, 0.02);
  ASSERT_TRUE(cp.run);
  EXPECT_EQ(cp.run->world().stepCount(), original.world().stepCount());
}

TEST(NodeCheckpoint, ARunAfterAShortStructureRunMeasuresFromTheConfigsSteadyStart)
{
  // The short run's steady start at its travel's end did not stay: a longer run after it kept
  // 0.02 m instead of the config's 0.3 m, and a checkpoint of that run saved the config so.
  RunConfig config(loadStructureFile(RIDGE_CONFIG_DIR "/structure_quick.yaml", { "run.threads=1" }));
  const double given_m = config.structure()->spec.steady_from_m;
  ASSERT_GT(given_m, 0.02);
  config.setMotion(0.03, 0.02);
  EXPECT_EQ(config.structure()->spec.steady_from_m, 0.02);
  config.setMotion(0.03, given_m + 0.5);
  EXPECT_EQ(config.structure()->spec.steady_from_m, given_m);
  EXPECT_EQ(loadRunText(YAML::Dump(config.toYaml()), Scenario::Structure, "copy").structure()->spec.steady_from_m,
            given_m);
}

TEST_F(NodeCheckpointTest, OtherCheckpointsAndBadFilesAreRefusedWithTheReason)
{
  const DrivenRun run = config_.makeRun(keel_);
  NodeRunState state;
  const auto refusal = [&](const std::string& payload) -> std::string {
    writeCheckpointFile(path_, payload);
    try
    {
      readNodeCheckpoint(path_);
    }
    catch (const StateError& e)
    {
      return e.what();
    }
    return "accepted";
  };
  // A checkpoint of ridge_dem is not a node's.
  StateWriter cli;
  saveRunSetup(cli, "ridge_dem", config_, keel_);
  EXPECT_NE(refusal(cli.bytes()).find("a checkpoint of 'ridge_dem', not of ridge_sim_node"), std::string::npos);
  // There is no run to go on with while packing.
  state.phase = Phase::Packing;
  EXPECT_EQ(refusal(nodeCheckpointPayload(config_, keel_, run, state)), "corrupt: its phase is 0");
  // Bytes after the state.
  state.phase = Phase::Ready;
  EXPECT_EQ(refusal(nodeCheckpointPayload(config_, keel_, run, state) + "x"),
            "corrupt: bytes are left after its state");
  // A truncated file.
  writeCheckpointFile(path_, nodeCheckpointPayload(config_, keel_, run, state));
  std::string whole;
  {
    std::ifstream in(path_, std::ios::binary);
    whole.assign(std::istreambuf_iterator<char>(in), {});
  }
  {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << whole.substr(0, whole.size() / 2);
  }
  EXPECT_THROW(readNodeCheckpoint(path_), StateError);
  EXPECT_THROW(readNodeCheckpoint(path_ + ".none"), StateError);
}
