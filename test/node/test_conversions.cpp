// The node's message conversions (conversions.h) as pure functions, without a ROS master.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "conversions.h"
#include "markers.h"
#include "names.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/config/structure_config.h"
#include "packing_io.h"
#include "node_options.h"
#include "node_test_support.h"

using namespace ice_ridge_dem;
using namespace ice_ridge_dem::node;

namespace
{
/// A small punch on a hand-made keel: a ring of blocks under the layer, bonded to it.
class SmallPunch : public ::testing::Test
{
protected:
  SmallPunch()
  {
    spec_.geometry.domain_radius_m = 1.5;
    spec_.geometry.keel_thickness_m = 0.6;
    spec_.geometry.indenter_diameter_m = 0.6;
    spec_.threads = 1;
    // apart from each other and the indenter
    run_ = std::make_unique<DrivenRun>(makePunchRun(spec_, describeKeel(spec_, ringOfBlocks(spec_, 8, 0.9, 0.25))));
    for (int s = 0; s < 20; ++s)
      run_->step();
  }

  PunchSpec spec_;
  std::unique_ptr<DrivenRun> run_;
};
}  // namespace

TEST_F(SmallPunch, LoadMessageCopiesTheSampleAndNeverCarriesNaN)
{
  const ros::Time stamp(12.5);
  DrivenSample sample = run_->history().back();
  sample.peak_since_last_n = sample.force_n + 10.0;
  const auto msg = loadMessage(sample, stamp, "sim/indenter", 7, Phase::Running);
  ASSERT_TRUE(msg);
  EXPECT_EQ(msg->header.stamp, stamp);
  EXPECT_EQ(msg->header.frame_id, "sim/indenter");
  EXPECT_EQ(msg->run_id, 7u);
  EXPECT_EQ(msg->phase, "running");
  EXPECT_EQ(msg->displacement_m, sample.displacement_m);
  EXPECT_EQ(msg->velocity_mps, spec_.indenter_velocity_mps);  // downward positive
  EXPECT_EQ(msg->force_n, sample.force_n);
  EXPECT_EQ(msg->peak_force_n, sample.force_n + 10.0);
  EXPECT_EQ(msg->bonds_broken, sample.bonds.broken);
  for (double DrivenSample::*field : { &DrivenSample::force_n, &DrivenSample::peak_since_last_n,
                                       &DrivenSample::displacement_m, &DrivenSample::velocity_mps })
  {
    DrivenSample bad = sample;
    bad.*field = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(loadMessage(bad, stamp, "f", 1, Phase::Running));
    bad.*field = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(loadMessage(bad, stamp, "f", 1, Phase::Running));
  }
}

TEST_F(SmallPunch, TheRunsSamplesCarryThePeakOfEveryStepBetweenThem)
{
  // Every step's force, against the samples' peaks: each sample's peak is the largest force of
  // the steps since the sample before it, its own step's included.
  double largest = -std::numeric_limits<double>::infinity();
  std::size_t seen = run_->history().size();
  for (int s = 0; s < 400; ++s)
  {
    run_->step();
    largest = std::max(largest, run_->forceN());
    if (run_->history().size() > seen)
    {
      seen = run_->history().size();
      EXPECT_EQ(run_->history().back().peak_since_last_n, largest) << "step " << s;
      EXPECT_GE(run_->history().back().peak_since_last_n, run_->history().back().force_n);
      largest = -std::numeric_limits<double>::infinity();
    }
  }
  EXPECT_GT(seen, 3u);
}

TEST_F(SmallPunch, WrenchBondsAndTransformCopyTheWorld)
{
  std_msgs::Header header;
  header.stamp = ros::Time(3.0);
  header.frame_id = "indenter";
  const auto wrench = bodyWrenchMessage(*run_, header, bodyTopics(Scenario::Punch).wrench_sign);
  ASSERT_TRUE(wrench);
  const World& world = run_->world();
  EXPECT_EQ(wrench->header.frame_id, "indenter");
  EXPECT_EQ(wrench->wrench.force.z, world.wallForceN(run_->bodyWall()).z());
  EXPECT_EQ(wrench->wrench.torque.x, world.wallTorqueNm(run_->bodyWall()).x());

  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(wrenchMessage(header, Vec3(1.0, nan, 2.0), Vec3::Zero()));  // NaN is never published
  EXPECT_FALSE(wrenchMessage(header, Vec3::Zero(), Vec3(0.0, 0.0, std::numeric_limits<double>::infinity())));
  const auto finite = wrenchMessage(header, Vec3(1.0, 2.0, 3.0), Vec3(4.0, 5.0, 6.0));
  ASSERT_TRUE(finite);
  EXPECT_EQ(finite->wrench.torque.y, 5.0);

  const BondCounts counts = world.bondCounts();
  ASSERT_GT(counts.intact + counts.softening, 0u);  // the blocks are bonded to the layer
  const BondState bonds = bondStateMessage(world, ros::Time(3.0), 0);
  EXPECT_EQ(bonds.intact, counts.intact);
  EXPECT_EQ(bonds.softening, counts.softening);
  EXPECT_EQ(bonds.broken, counts.broken);
  EXPECT_EQ(bonds.broken_since_last, counts.broken);
  EXPECT_GE(bonds.max_utilisation, 0.0);
  EXPECT_LT(bonds.max_utilisation, 1.0);
  EXPECT_EQ(bondStateMessage(world, ros::Time(3.0), counts.broken + 5).broken_since_last, 0u);  // a new run

  const auto tf = bodyTransform(run_->bodyPositionM(), ros::Time(3.0), "a/world", "a/indenter");
  EXPECT_EQ(tf.header.frame_id, "a/world");
  EXPECT_EQ(tf.child_frame_id, "a/indenter");
  EXPECT_EQ(tf.transform.translation.z, world.wallOffsetM(run_->bodyWall()).z());
  EXPECT_LT(tf.transform.translation.z, 0.0);  // moved down
  EXPECT_EQ(tf.transform.rotation.w, 1.0);
}

TEST_F(SmallPunch, MarkersHoldEveryBlockAndNoNaN)
{
  const auto markers = worldMarkers(run_->world(), {}, ros::Time(1.0), "w");
  std::size_t spheres = 0;
  bool bonds = false;
  for (const auto& m : markers.markers)
  {
    EXPECT_EQ(m.header.frame_id, "w");
    if (m.ns == "particles")
      spheres += m.points.size();
    bonds = bonds || m.ns == "bonds";
    for (const auto& p : m.points)
      EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  }
  EXPECT_EQ(spheres, 8u);
  EXPECT_TRUE(bonds);
}

TEST(Conversions, StatusCopiesTheSnapshotAndSendsNoNaN)
{
  EngineSnapshot snap;
  snap.clock_s = 42.0;
  snap.sim_time_s = 2.0;
  snap.step = 1234;
  snap.time_step_s = 1e-5;
  snap.particle_count = 10;
  snap.bond_count = 20;
  const SimStatus s = statusMessage(snap, Phase::Paused, "paused", 3, std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_EQ(s.header.stamp, ros::Time(42.0));
  EXPECT_EQ(s.phase, "paused");
  EXPECT_EQ(s.message, "paused");
  EXPECT_EQ(s.run_id, 3u);
  EXPECT_EQ(s.sim_time_s, 2.0);
  EXPECT_EQ(s.step, 1234u);
  EXPECT_EQ(s.time_step_s, 1e-5);
  EXPECT_EQ(s.particle_count, 10u);
  EXPECT_EQ(s.bond_count, 20u);
  EXPECT_EQ(s.real_time_factor, 0.0);
  EXPECT_EQ(s.target_real_time_factor, 1.0);
}

TEST(Conversions, BondParamsRoundTripAndCheck)
{
  SetBondParams::Request req;
  req.normal_stiffness_npm3 = 2e8;
  req.shear_factor = 0.5;
  req.strength_pa = 1.5e5;
  req.disk_scale = 0.4;
  req.dissipation_distance_m = 3e-5;
  const BondParams p = withBondFields(req, BondParams());
  EXPECT_FALSE(checkBondParams(p));
  EXPECT_TRUE(bondFieldsDiffer(p, BondParams()));
  EXPECT_FALSE(bondFieldsDiffer(p, p));
  GetBondParams::Response res;
  setBondFields(res, p);
  EXPECT_EQ(res.normal_stiffness_npm3, 2e8);
  EXPECT_EQ(res.shear_factor, 0.5);
  EXPECT_EQ(res.strength_pa, 1.5e5);
  EXPECT_EQ(res.disk_scale, 0.4);
  EXPECT_EQ(res.dissipation_distance_m, 3e-5);
  req.dissipation_distance_m = 5e-324;  // a denormal: the envelope's slope overflows
  EXPECT_EQ(checkBondParams(withBondFields(req, BondParams())).value_or("accepted"),
            "dissipation_distance_m: 5e-324 is outside the allowed range [1e-09, 0.001]");
  req.dissipation_distance_m = 3e-5;
  req.strength_pa = std::numeric_limits<double>::quiet_NaN();
  const auto error = checkBondParams(withBondFields(req, BondParams()));
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("strength_pa"), std::string::npos);
}

// Issue 13, item 15: start_punch took 5e-324 m/s, a run that never ends. The velocity has one
// range, the config's (indenterVelocityRange), refused outside it naming the field and the range.
TEST(Conversions, PunchMotionHasTheConfigsRanges)
{
  const RunConfig config(loadPunchFile(RIDGE_CONFIG_DIR "/punch_quick.yaml"));
  ASSERT_EQ(config.punch()->spec.geometry.keel_thickness_m + config.punch()->spec.geometry.layer_thickness_m, 2.35);
  EXPECT_FALSE(config.checkMotion(1e-4, 0.3));
  EXPECT_FALSE(config.checkMotion(1.0, 2.35));
  const std::pair<double, const char*> bad[] = { { 5e-324, "5e-324" }, { 9.9e-5, "9.9e-05" }, { 1.01, "1.01" },
                                                 { -0.03, "-0.03" },   { 0.0, "0" } };
  for (const auto& [velocity, printed] : bad)
    EXPECT_EQ(config.checkMotion(velocity, 0.3).value_or("accepted"),
              std::string("velocity_mps: ") + printed + " is outside the allowed range [0.0001, 1]");
  EXPECT_EQ(config.checkMotion(std::nan(""), 0.3).value_or("accepted"),
            "velocity_mps: NaN is not allowed (allowed range [0.0001, 1])");
  EXPECT_EQ(config.checkMotion(0.03, 2.36).value_or("accepted"),
            "final_displacement_m: 2.36 is outside the allowed range (0, 2.35]");
  EXPECT_EQ(config.checkMotion(1e-5, 0.3, { "indenter_velocity_mps", "final_displacement_m" }).value_or("accepted"),
            "indenter_velocity_mps: 1e-05 is outside the allowed range [0.0001, 1]");
  // The range the config reads run.indenter_velocity_mps with: the same words.
  EXPECT_EQ(indenterVelocityRange().describe(), "[0.0001, 1]");
  try
  {
    loadPunchFile(RIDGE_CONFIG_DIR "/punch_quick.yaml", { "run.indenter_velocity_mps=5e-324" });
    ADD_FAILURE() << "5e-324 m/s accepted";
  }
  catch (const ConfigError& e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.indenter_velocity_mps: "), std::string::npos) << what;
    EXPECT_NE(what.find(" is outside the allowed range [0.0001, 1]"), std::string::npos) << what;
  }
}

TEST(NodeOptions, ValuesOutsideTheirRangesAreNamed)
{
  NodeOptions o;
  o.config_file = "x.yaml";
  EXPECT_FALSE(checkNodeOptions(o));
  NodeOptions bad = o;
  bad.real_time_factor = -1.0;
  EXPECT_NE(checkNodeOptions(bad)->find("~real_time_factor"), std::string::npos);
  bad = o;
  bad.marker_rate_hz = 0.0;
  EXPECT_NE(checkNodeOptions(bad)->find("~marker_rate_hz"), std::string::npos);
  bad = o;
  bad.frame_prefix = "a b";
  EXPECT_NE(checkNodeOptions(bad)->find("~frame_prefix"), std::string::npos);
  for (const char* absolute : { "/abs/", "/", "a//b/" })
  {
    bad.frame_prefix = absolute;
    EXPECT_EQ(checkNodeOptions(bad).value_or("accepted").rfind("~frame_prefix: \"" + std::string(absolute), 0), 0u)
        << absolute;
  }
  bad.frame_prefix = "left/";
  EXPECT_FALSE(checkNodeOptions(bad));
  bad = o;
  bad.seed = -5;
  EXPECT_NE(checkNodeOptions(bad)->find("~seed"), std::string::npos);
  bad = o;
  bad.full_marker_rate_hz = 0.0;
  EXPECT_EQ(checkNodeOptions(bad).value_or(""), "~full_marker_rate_hz: 0 is outside the allowed range (0, 100]");
  for (double width : { 0.0, -1.0, 101.0, std::nan("") })
  {
    bad = o;
    bad.section.width_m = width;
    EXPECT_NE(checkNodeOptions(bad).value_or("").find("~section_width_m: "), std::string::npos) << width;
    EXPECT_NE(checkNodeOptions(bad).value_or("").find("(0, 100]"), std::string::npos) << width;
  }
  bad = o;
  bad.section.width_m = 100.0001;  // quoted as given: it was "100 is outside (0, 100]"
  EXPECT_EQ(checkNodeOptions(bad).value_or(""), "~section_width_m: 100.0001 is outside the allowed range (0, 100]");
}

TEST(Conversions, DiagnosticsWarnBelowThePaceAndErrOnAFailedRun)
{
  using diagnostic_msgs::DiagnosticStatus;
  EngineSnapshot snap;
  snap.step = 10;
  diagnostic_updater::DiagnosticStatusWrapper status;
  fillDiagnostics(status, snap, Phase::Failed, "unstable run at t = 1 s", 0.0, 0.0, 1e-4);
  EXPECT_EQ(status.level, DiagnosticStatus::ERROR);
  EXPECT_NE(status.message.find("unstable"), std::string::npos);
  diagnostic_updater::DiagnosticStatusWrapper slow;
  fillDiagnostics(slow, snap, Phase::Running, "running", 0.5, 1.0, 1e-4);
  EXPECT_EQ(slow.level, DiagnosticStatus::WARN);
  diagnostic_updater::DiagnosticStatusWrapper fine;
  fillDiagnostics(fine, snap, Phase::Running, "running", 0.95, 1.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(fine.level, DiagnosticStatus::OK);
  bool has_phase = false;
  for (const auto& kv : fine.values)
  {
    has_phase = has_phase || (kv.key == "phase" && kv.value == "running");
    EXPECT_NE(kv.value, "nan") << kv.key;
  }
  EXPECT_TRUE(has_phase);
}

// The paper's keel (docs/punch_keel_seed1.csv, 4301 blocks, bonds formed): the marker array a bag
// and rviz get (issue 14, item 3). It was 1.09 MB with a colour per bond vertex.
TEST(Conversions, MarkersOfThePaperKeelFitABag)
{
  PunchConfig config = loadPunchFile(RIDGE_CONFIG_DIR "/punch_paper.yaml", { "run.threads=1" });
  const Keel keel = describeKeel(config.spec, readPackingCsv(RIDGE_DOCS_DIR "/punch_keel_seed1.csv"));
  const DrivenRun run = makePunchRun(config.spec, keel);
  const auto markers = worldMarkers(run.world(), {}, ros::Time(1.0), "world");
  const double bytes = ros::serialization::serializationLength(markers);
  const auto section = sectionMarkers(run.world(), {}, Section(), ros::Time(1.0), "world");
  const double section_bytes = ros::serialization::serializationLength(section);
  std::printf("paper keel: %zu blocks, %zu pair bonds, markers %.0f bytes, section (1 m) %.0f bytes\n",
              run.world().particles().size(), run.world().pairBonds().size(), bytes, section_bytes);
  EXPECT_LT(bytes, 0.75e6);
  // At the default ~marker_max_bytes_per_s (1e6) that is at most 1.4 arrays a second, 1 MB/s.
  // The section, a 1 m slab of the 20 m domain, is a tenth of it.
  EXPECT_LT(section_bytes, 0.1 * bytes);
}

namespace
{
std::size_t pointsOf(const visualization_msgs::MarkerArray& array, const std::string& ns, int id = -1)
{
  std::size_t n = 0;
  for (const auto& m : array.markers)
    if (m.ns == ns && (id < 0 || m.id == id))
      n += m.points.size();
  return n;
}

const visualization_msgs::Marker& markerOf(const visualization_msgs::MarkerArray& array, const std::string& ns, int id)
{
  for (const auto& m : array.markers)
    if (m.ns == ns && m.id == id)
      return m;
  throw std::runtime_error("no marker " + ns + " " + std::to_string(id));
}

/// The punch's geometry by hand (domain wall 2 m, the layer's ring reaching to 3 m as the engine
/// has it, the indenter in its 0.4 m hole) and two bonded pairs of blocks under the layer: one in
/// the plane y = 0, one 1 m off it.
World sectionWorld()
{
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.time_step_s = 1e-5;
  s.threads = 1;
  World world(s);
  WallSpec domain;
  domain.type = WallType::Cylinder;
  domain.radius_m = 2.0;
  world.addWall(domain);
  WallSpec layer;
  layer.type = WallType::Ring;
  layer.inner_radius_m = 0.4;
  layer.radius_m = 3.0;
  layer.bottom_m = -0.76;
  layer.top_m = 0.09;
  world.addWall(layer);
  WallSpec plug = layer;
  plug.inner_radius_m = 0.0;
  plug.radius_m = 0.4;
  world.addWall(plug);
  int id = 0;
  for (double y : { 0.0, 1.0 })
    for (double x : { 1.0, 1.5 })
    {
      ParticleSpec p;
      p.id = id++;
      p.radius_m = 0.25;
      p.position_m = Vec3(x, y, -1.2);
      world.addParticle(p);
    }
  world.formBonds(BondParams(), 0.0);
  return world;
}

bool allFinite(const visualization_msgs::MarkerArray& array)
{
  for (const auto& m : array.markers)
    for (const auto& p : m.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return false;
  return true;
}
}  // namespace

// Issue 14, item 1: the section view. Only what lies in the slab is drawn, by state: green intact,
// yellow softening, red broken where they broke.
TEST(SectionMarkers, OnlyTheSlabIsDrawnColouredByState)
{
  const World world = sectionWorld();
  ASSERT_EQ(world.pairBonds().size(), 2u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BondPlace> broken = {
    { Vec3(-1.0, 0.2, -1.0), Vec3(-0.5, 0.2, -1.0) },  // in the slab |y| <= 0.5
    { Vec3(-1.0, 0.2, -1.0), Vec3(-0.5, 0.8, -1.0) },  // one end out
    { Vec3(0.0, 0.0, nan), Vec3(0.0, 0.0, 0.0) },      // nowhere: never drawn
  };
  const auto section = sectionMarkers(world, broken, Section{ SectionPlane::XZ, 1.0 }, ros::Time(2.0), "w");
  EXPECT_TRUE(allFinite(section));
  EXPECT_EQ(pointsOf(section, "section_blocks"), 2u);    // the pair at y = 0
  EXPECT_EQ(pointsOf(section, "section_bonds", 0), 2u);  // its bond, intact; the other is 1 m off
  EXPECT_EQ(pointsOf(section, "section_bonds", 1), 0u);
  // rviz refuses a list without points and keeps showing the old one: an empty list is a DELETE.
  EXPECT_EQ(markerOf(section, "section_bonds", 1).action, visualization_msgs::Marker::DELETE);
  for (const auto& m : section.markers)
    if (m.action == visualization_msgs::Marker::ADD && m.type != visualization_msgs::Marker::CUBE)
    {
      EXPECT_FALSE(m.points.empty()) << m.ns << " " << m.id;
    }
  const auto& red = markerOf(section, "section_bonds", 2);
  ASSERT_EQ(red.points.size(), 2u);
  EXPECT_EQ(red.points[0].x, -1.0);
  EXPECT_EQ(red.points[1].x, -0.5);
  const auto& green = markerOf(section, "section_bonds", 0);
  const auto& yellow = markerOf(section, "section_bonds", 1);
  EXPECT_GT(green.color.g, 0.5f);
  EXPECT_LT(green.color.r, 0.5f);
  EXPECT_GT(yellow.color.r, 0.5f);
  EXPECT_GT(yellow.color.g, 0.5f);
  EXPECT_GT(red.color.r, 0.5f);
  EXPECT_LT(red.color.g, 0.5f);
  EXPECT_GT(red.scale.x, green.scale.x);  // the failures stand out
  for (const auto& m : section.markers)
  {
    EXPECT_EQ(m.header.frame_id, "w");
    EXPECT_EQ(m.header.stamp, ros::Time(2.0));
    if (m.ns == "section_blocks")
    {
      EXPECT_LT(m.color.a, 0.5f);  // translucent, so that the bonds show
    }
  }
  // A wider slab takes the other pair in; the yz plane (|x| <= 0.5) none of the blocks.
  EXPECT_EQ(pointsOf(sectionMarkers(world, broken, Section{ SectionPlane::XZ, 2.1 }, ros::Time(), "w"),
                     "section_bonds", 0), 4u);
  const auto yz = sectionMarkers(world, broken, Section{ SectionPlane::YZ, 1.0 }, ros::Time(), "w");
  EXPECT_EQ(pointsOf(yz, "section_blocks"), 0u);
  EXPECT_EQ(pointsOf(yz, "section_bonds", 0), 0u);
  EXPECT_EQ(pointsOf(yz, "section_bonds", 2), 0u);  // x = -1 and -0.5: outside |x| <= 0.5

  // The full view has everything, the nowhere place excepted.
  const auto full = worldMarkers(world, broken, ros::Time(2.0), "w");
  EXPECT_TRUE(allFinite(full));
  EXPECT_EQ(pointsOf(full, "particles"), 4u);
  EXPECT_EQ(pointsOf(full, "bonds", 0), 4u);
  EXPECT_EQ(pointsOf(full, "bonds", 2), 4u);
}

// The geometry's cut: the layer either side of its hole and only up to the domain wall (its ring
// reaches 1 m beyond it), the indenter in the hole; in 3-D the layer is the ring it is.
TEST(SectionMarkers, TheLayerIsARingWithItsHoleWithinTheDomain)
{
  const World world = sectionWorld();
  for (const Section& section : { Section{ SectionPlane::XZ, 1.0 }, Section{ SectionPlane::YZ, 0.5 } })
  {
    const auto cut = sectionMarkers(world, {}, section, ros::Time(), "w");
    std::vector<const visualization_msgs::Marker*> boxes;
    for (const auto& m : cut.markers)
      if (m.ns == "section_geometry")
        boxes.push_back(&m);
    ASSERT_EQ(boxes.size(), 5u);  // two pieces of layer, the indenter, the wall on either side
    const Vec3 along = section.along();
    const auto centre = [&](const visualization_msgs::Marker& m) {
      return Vec3(m.pose.position.x, m.pose.position.y, m.pose.position.z).dot(along);
    };
    const visualization_msgs::Marker &left = *boxes[0], &right = *boxes[1], &plug = *boxes[2];
    EXPECT_DOUBLE_EQ(left.scale.x, 1.6);  // from the hole (0.4) to the domain wall (2), not to 3
    EXPECT_DOUBLE_EQ(right.scale.x, 1.6);
    EXPECT_DOUBLE_EQ(centre(left), -1.2);
    EXPECT_DOUBLE_EQ(centre(right), 1.2);
    EXPECT_DOUBLE_EQ(left.scale.y, section.width_m);
    EXPECT_DOUBLE_EQ(left.scale.z, 0.85);
    EXPECT_DOUBLE_EQ(plug.scale.x, 0.8);
    EXPECT_DOUBLE_EQ(centre(plug), 0.0);
    EXPECT_DOUBLE_EQ(centre(*boxes[3]), -2.0);
    EXPECT_DOUBLE_EQ(centre(*boxes[4]), 2.0);
    const double yaw = 2.0 * std::atan2(left.pose.orientation.z, left.pose.orientation.w);
    EXPECT_NEAR(yaw, section.yawRad(), 1e-12);  // the boxes lie along the plane
  }
  const auto full = worldMarkers(world, {}, ros::Time(), "w");
  const visualization_msgs::Marker* ring = nullptr;
  for (const auto& m : full.markers)
    if (m.ns == "geometry" && m.type == visualization_msgs::Marker::TRIANGLE_LIST)
      ring = &m;
  ASSERT_TRUE(ring);
  double r_min = 1e9, r_max = 0.0;
  for (const auto& p : ring->points)
  {
    r_min = std::min(r_min, std::hypot(p.x, p.y));
    r_max = std::max(r_max, std::hypot(p.x, p.y));
  }
  EXPECT_NEAR(r_min, 0.4, 1e-12);  // the hole
  EXPECT_NEAR(r_max, 2.0, 1e-12);  // the domain, not the engine's 3 m
  EXPECT_EQ(ring->points.size() % 3, 0u);
  for (const auto& m : full.markers)
    if (m.ns == "geometry" && m.type == visualization_msgs::Marker::CYLINDER)
    {
      EXPECT_LE(m.scale.x, 0.8);  // only the indenter is a solid disk
    }
}

TEST(Section, PlanesSlabAndFrame)
{
  const Section xz{ SectionPlane::XZ, 1.0 }, yz{ SectionPlane::YZ, 1.0 };
  EXPECT_EQ(xz.along(), Vec3::UnitX());
  EXPECT_EQ(xz.normal(), Vec3::UnitY());
  EXPECT_EQ(yz.along(), Vec3::UnitY());
  EXPECT_EQ(yz.normal(), -Vec3::UnitX());
  EXPECT_TRUE(xz.contains(Vec3(3.0, 0.5, -2.0)));
  EXPECT_FALSE(xz.contains(Vec3(0.0, -0.51, 0.0)));
  EXPECT_TRUE(yz.contains(Vec3(-0.5, 7.0, 0.0)));
  EXPECT_FALSE(yz.contains(Vec3(0.6, 0.0, 0.0)));
  EXPECT_EQ(sectionPlaneNamed("yz"), SectionPlane::YZ);
  EXPECT_EQ(sectionPlaneName(SectionPlane::XZ), std::string("xz"));
  EXPECT_FALSE(sectionPlaneNamed("xy"));
  const auto tf = sectionTransform(yz, ros::Time(0), "a/world", "a/section");
  EXPECT_EQ(tf.header.frame_id, "a/world");
  EXPECT_EQ(tf.child_frame_id, "a/section");
  EXPECT_NEAR(tf.transform.rotation.z, std::sqrt(0.5), 1e-15);  // 90 degrees about z
  EXPECT_NEAR(tf.transform.rotation.w, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(sectionTransform(xz, ros::Time(0), "w", "s").transform.rotation.w, 1.0);
}

// Broken bonds are drawn where they broke: their places are the blocks' positions at the step
// they failed in, kept while the blocks move on.
TEST(Section, BreakPlacesAreWhereTheBondsBroke)
{
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.time_step_s = 1e-5;
  s.threads = 1;
  World world(s);
  ParticleSpec a, b;
  a.id = 0;
  a.radius_m = b.radius_m = 0.25;
  b.id = 1;
  b.position_m = Vec3(0.5, 0.0, 0.0);
  b.velocity_mps = Vec3(0.5, 0.0, 0.0);  // pulled away from a
  b.kinematic = true;
  world.addParticle(a);
  world.addParticle(b);
  BondParams weak;
  weak.strength_pa = 1e3;
  ASSERT_EQ(world.formBonds(weak, 0.0), 1u);
  std::vector<BondPlace> places;
  Vec3 a_at_break, b_at_break;
  for (int k = 0; k < 20000 && world.brokenBonds().empty(); ++k)
  {
    world.step();
    appendBreakPlaces(world, places);
    a_at_break = world.particles().x_m[0];
    b_at_break = world.particles().x_m[1];
  }
  ASSERT_EQ(world.brokenBonds().size(), 1u);
  ASSERT_EQ(places.size(), 1u);
  EXPECT_EQ(places[0].a_m, a_at_break);
  EXPECT_EQ(places[0].b_m, b_at_break);
  for (int k = 0; k < 100; ++k)
  {
    world.step();
    appendBreakPlaces(world, places);
  }
  ASSERT_EQ(places.size(), 1u);
  EXPECT_EQ(places[0].b_m, b_at_break);  // kept where it broke
  EXPECT_GT(world.particles().x_m[1].x(), b_at_break.x());
  std::vector<BondPlace> stale(3);  // of an earlier run, with more failures
  appendBreakPlaces(world, stale);
  EXPECT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0].b_m, world.particles().x_m[1]);
}

// The structure scenario served by the node (issue 15, item 4).
namespace
{
/// A tiny structure run: a 4 m x 3 m domain, a 0.8 m structure and one block on its line of
/// travel, 5 cm ahead of its face, pressed up against the layer.
StructureSpec tinyStructureSpec()
{
  StructureSpec spec;
  PunchSpec& k = spec.keel;
  k.geometry.domain_box = PlanBox{ 4.0, 3.0 };
  k.geometry.keel_thickness_m = 0.8;
  k.form_bonds = false;
  k.threads = 1;
  k.output_interval_s = 0.02;
  spec.diameter_m = 0.8;
  spec.velocity_mps = 0.03;
  spec.start_x_m = -0.8;
  spec.travel_m = 0.08;
  spec.steady_from_m = 0.04;
  return spec;
}

Keel blockAheadOfStructure(const StructureSpec& spec)
{
  const double r = 0.3;
  ParticleSpec p;
  p.id = 0;
  p.radius_m = r;
  p.position_m = Vec3(spec.start_x_m + 0.5 * spec.diameter_m + r + 0.05, 0.0, layerUndersideZM(spec.keel) - r);
  Keel keel;
  keel.blocks = { p };
  return keel;
}
}  // namespace

TEST(StructureConversions, TheWrenchIsTheLoadAlongTheTravelAndTheFrameFollowsTheAxis)
{
  const StructureSpec spec = tinyStructureSpec();
  DrivenRun run = makeStructureRun(spec, blockAheadOfStructure(spec));
  std_msgs::Header header;
  header.stamp = ros::Time(2.5);
  header.frame_id = "structure";
  // At rest, before contact: no load, the frame at the start, at the water line.
  const double sign = bodyTopics(Scenario::Structure).wrench_sign;
  const auto rest = bodyWrenchMessage(run, header, sign);
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->header.frame_id, "structure");
  EXPECT_EQ(rest->header.stamp, ros::Time(2.5));
  EXPECT_EQ(rest->wrench.force.x, 0.0);
  geometry_msgs::TransformStamped tf = bodyTransform(run.bodyPositionM(), ros::Time(2.5), "world", "structure");
  EXPECT_EQ(tf.header.frame_id, "world");
  EXPECT_EQ(tf.child_frame_id, "structure");
  EXPECT_DOUBLE_EQ(tf.transform.translation.x, spec.start_x_m);
  EXPECT_EQ(tf.transform.translation.y, 0.0);
  EXPECT_EQ(tf.transform.translation.z, 0.0);
  EXPECT_EQ(tf.transform.rotation.w, 1.0);
  double most_along_x = 0.0;
  while (!run.finished())
  {
    run.step();
    const auto w = bodyWrenchMessage(run, header, sign);
    ASSERT_TRUE(w);
    // force.csv's horizontal_force_n, positive along the travel (+x) in contact; z is minus
    // vertical_force_n (the force the structure puts on the keel).
    EXPECT_EQ(w->wrench.force.x, run.forceN());
    EXPECT_EQ(w->wrench.force.z, -run.world().wallForceN(run.bodyWall()).z());
    most_along_x = std::max(most_along_x, w->wrench.force.x);
  }
  EXPECT_GT(most_along_x, 10.0);
  tf = bodyTransform(run.bodyPositionM(), ros::Time(3.0), "world", "structure");
  EXPECT_NEAR(tf.transform.translation.x, spec.start_x_m + spec.travel_m, 1e-4);  // within a step
  EXPECT_NEAR(tf.transform.translation.x, spec.start_x_m + run.displacementM(), 1e-12);
}

TEST(StructureConversions, MarkersDrawTheStructureWhereItIsNow)
{
  const StructureSpec spec = tinyStructureSpec();
  DrivenRun run = makeStructureRun(spec, blockAheadOfStructure(spec));
  for (int i = 0; i < 200; ++i)
    run.step();
  const visualization_msgs::MarkerArray markers = worldMarkers(run.world(), {}, ros::Time(1.0), "world");
  int cylinders = 0;
  for (const visualization_msgs::Marker& m : markers.markers)
    if (m.ns == "geometry" && m.type == visualization_msgs::Marker::CYLINDER)
    {
      ++cylinders;
      EXPECT_NEAR(m.pose.position.x, spec.start_x_m + run.displacementM(), 1e-12);
      EXPECT_EQ(m.pose.position.y, 0.0);
      EXPECT_DOUBLE_EQ(m.scale.x, spec.diameter_m);
      EXPECT_NEAR(m.scale.z, layerFreeboardM(spec.keel) - structureBottomZM(spec), 1e-9);
    }
  EXPECT_EQ(cylinders, 1);
  EXPECT_GT(run.displacementM(), 0.0);
}

TEST(StructureConversions, MotionHasTheStructureConfigsRanges)
{
  StructureConfig structure;
  structure.spec = tinyStructureSpec();
  const RunConfig config(structure);
  // Room ahead: half the length 2, less a block's diameter (4 radius_max 0.4725), the radius 0.4,
  // from the start -0.8: 1.455 m.
  EXPECT_FALSE(config.checkMotion(0.03, 0.6));
  EXPECT_FALSE(config.checkMotion(1.0, 1.455 - 1e-9));
  const auto slow = config.checkMotion(0.0, 0.6);
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->rfind("velocity_mps: 0 is outside", 0), 0u) << *slow;
  const auto too_slow = config.checkMotion(5e-5, 0.6);  // the indenter's range: [1e-4, 1]
  ASSERT_TRUE(too_slow);
  EXPECT_EQ(*too_slow, "velocity_mps: 5e-05 is outside the allowed range [0.0001, 1]");
  EXPECT_FALSE(config.checkMotion(1e-4, 0.6));
  const auto far = config.checkMotion(0.03, 1.5);
  ASSERT_TRUE(far);
  EXPECT_EQ(far->rfind("final_displacement_m: 1.5 is outside", 0), 0u) << *far;
  EXPECT_TRUE(config.checkMotion(0.03, 0.0));
  EXPECT_TRUE(config.checkMotion(std::nan(""), 0.6));
  const auto named = config.checkMotion(2.0, 0.6, { "structure_velocity", "travel" });
  ASSERT_TRUE(named);
  EXPECT_EQ(named->rfind("structure_velocity: 2 is outside", 0), 0u) << *named;
  // The config reads structure.travel_m with the same range.
  const std::string range = structureTravelRange(structure.spec).describe();
  EXPECT_EQ(config.checkMotion(0.03, 9.0).value_or(""), "final_displacement_m: 9 is outside the allowed range " + range);
}

TEST(StructureConversions, TheLoadMessageCopiesTheRunsSample)
{
  const StructureSpec spec = tinyStructureSpec();
  DrivenRun run = makeStructureRun(spec, blockAheadOfStructure(spec));
  while (run.history().size() < 4)
    run.step();
  const DrivenSample& sample = run.history().back();
  const auto msg = loadMessage(sample, ros::Time(4.0), "structure", 3, Phase::Running);
  ASSERT_TRUE(msg);
  EXPECT_EQ(msg->header.frame_id, "structure");
  EXPECT_EQ(msg->run_id, 3u);
  EXPECT_EQ(msg->phase, "running");
  EXPECT_EQ(msg->displacement_m, sample.displacement_m);
  EXPECT_EQ(msg->velocity_mps, spec.velocity_mps);
  EXPECT_EQ(msg->force_n, sample.force_n);
  EXPECT_EQ(msg->peak_force_n, sample.peak_since_last_n);
  EXPECT_EQ(msg->bonds_broken, 0u);
  const BodyTopics topics = bodyTopics(Scenario::Structure);
  EXPECT_STREQ(topics.load_topic, "structure/load");
  EXPECT_STREQ(topics.wrench_topic, "structure/force");
  EXPECT_STREQ(topics.frame, "structure");
  EXPECT_STREQ(bodyTopics(Scenario::Punch).load_topic, "indenter/force");
}

// Issue 27: a clump's members are drawn each clump in one shade, free spheres in the blocks'
// colour; a world of spheres alone sends no per-point colours (its messages stay as small).
TEST(ClumpMarkers, EachClumpIsOneColourAndFreeSpheresTheBlocksColour)
{
  WorldSettings settings;
  settings.time_step_s = 1e-4;
  settings.threads = 1;
  World world(settings);
  const auto slab = [](int id, double x, int first_id) {
    ClumpSpec c;
    c.id = id;
    c.position_m = Vec3(x, 0.0, 0.0);
    for (int k = 0; k < 3; ++k)
      c.members.push_back(ClumpMemberSpec{ first_id + k, Vec3(0.3 * k, 0.0, 0.0), 0.2 });
    return c;
  };
  world.addClump(slab(0, -2.0, 0));
  world.addClump(slab(1, 2.0, 3));
  ParticleSpec free_sphere;
  free_sphere.id = 6;
  free_sphere.radius_m = 0.2;
  free_sphere.position_m = Vec3(0.0, 3.0, 0.0);
  world.addParticle(free_sphere);
  world.evaluateForces();
  const auto markers = worldMarkers(world, {}, ros::Time(1.0), "w");
  EXPECT_EQ(pointsOf(markers, "particles"), 7u);
  std::map<int, std::set<std::tuple<float, float, float>>> shades;  // by clump (-1: free)
  for (const auto& m : markers.markers)
  {
    if (m.ns != "particles" || m.action != visualization_msgs::Marker::ADD)
      continue;
    ASSERT_EQ(m.colors.size(), m.points.size()) << "every point its colour";
    for (std::size_t k = 0; k < m.points.size(); ++k)
    {
      // Which body the point is: the nearest particle.
      const Vec3 at(m.points[k].x, m.points[k].y, m.points[k].z);
      std::size_t nearest = 0;
      for (std::size_t i = 0; i < world.particles().size(); ++i)
        if ((world.particles().x_m[i] - at).norm() < (world.particles().x_m[nearest] - at).norm())
          nearest = i;
      const auto& c = m.colors[k];
      shades[world.particles().clump_index[nearest]].insert({ c.r, c.g, c.b });
      EXPECT_EQ(c.a, m.color.a);
    }
  }
  ASSERT_EQ(shades.size(), 3u);
  for (const auto& [clump, set] : shades)
    EXPECT_EQ(set.size(), 1u) << "clump " << clump << " in one colour";
  EXPECT_NE(*shades[0].begin(), *shades[1].begin()) << "neighbouring clumps differ";
  const auto& block = markerOf(markers, "particles", 0).color;
  EXPECT_EQ(*shades[-1].begin(), std::make_tuple(block.r, block.g, block.b)) << "a free sphere in the blocks' colour";

  World spheres(settings);
  spheres.addParticle(free_sphere);
  for (const auto& m : worldMarkers(spheres, {}, ros::Time(1.0), "w").markers)
    EXPECT_TRUE(m.colors.empty()) << m.ns;
}
