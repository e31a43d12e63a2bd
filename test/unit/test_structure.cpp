// The keel against a structure (issue 15): the box domain of the keel's generator, the scenario's
// geometry and kinematics on a tiny keel, the sign and direction of the load, determinism over
// thread counts, and `ridge_dem structure` end to end with its config checks.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/keel_load.h"
#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/structure.h"
#include "test_support.h"

namespace ice_ridge_dem
{
namespace
{
/// A tiny structure scenario: a 4 m x 3 m domain, a 0.8 m keel, a 0.8 m structure.
StructureSpec tinySpec()
{
  StructureSpec spec;
  PunchSpec& k = spec.keel;
  k.geometry.domain_box = PlanBox{ 4.0, 3.0 };
  k.geometry.keel_thickness_m = 0.8;
  k.porosity_guess = 0.45;
  k.packing_max_time_s = 20.0;
  k.bond.strength_pa = 1e5;
  k.threads = 1;
  k.output_interval_s = 0.02;
  spec.diameter_m = 0.8;
  spec.velocity_mps = 0.03;
  spec.start_x_m = -0.8;
  spec.travel_m = 0.06;
  spec.steady_from_m = 0.03;
  return spec;
}

ParticleSpec block(int id, double x, double y, double z, double r = 0.3)
{
  ParticleSpec p;
  p.id = id;
  p.radius_m = r;
  p.position_m = Vec3(x, y, z);
  return p;
}

const Keel& tinyKeel()
{
  static const Keel keel = packKeel(tinySpec().keel);
  return keel;
}

TEST(StructureKeel, TheGeneratorPacksInABox)
{
  const StructureSpec spec = tinySpec();
  const Keel& keel = tinyKeel();
  ASSERT_GT(keel.blocks.size(), 10u);
  EXPECT_EQ(checkKeelBlocks(spec.keel, keel.blocks), "");
  for (const ParticleSpec& p : keel.blocks)
  {
    EXPECT_LE(std::abs(p.position_m.x()) + p.radius_m, 2.0 + 0.01) << p.id;
    EXPECT_LE(std::abs(p.position_m.y()) + p.radius_m, 1.5 + 0.01) << p.id;
  }
  EXPECT_NEAR(keelDomainAreaM2(spec.keel.geometry), 12.0, 1e-12);
  EXPECT_GT(keel.porosity, 0.2);
  EXPECT_LT(keel.porosity, 0.8);
  const std::vector<WallSpec> sides = domainSideWalls(10.0, PlanBox{ 4.0, 3.0 }, Material());
  ASSERT_EQ(sides.size(), 4u);
  for (const WallSpec& side : sides)
  {
    // Each plane faces in and passes through its side of the box.
    EXPECT_EQ(side.type, WallType::Plane);
    EXPECT_NEAR(side.point_m.dot(side.axis), -(std::abs(side.axis.x()) > 0.5 ? 2.0 : 1.5), 1e-12) << side.name;
  }
}

TEST(StructureGeometry, TheStructureStandsThroughTheKeelAndItsFootprintIsCleared)
{
  StructureSpec spec = tinySpec();
  spec.keel.form_bonds = false;
  const double z = layerUndersideZM(spec.keel) - 0.4;
  Keel keel;
  keel.blocks = { block(0, -0.8, 0.0, z), block(1, -0.8 + 0.69, 0.0, z), block(2, -0.8 + 0.71, 0.0, z),
                  block(3, 1.0, 1.0, z), block(4, -0.8, -0.65, z, 0.3) };
  // Block 1 overlaps the structure by 1 cm, block 4 by 5 cm; block 2 clears it by 1 cm.
  const std::vector<ParticleSpec> clear = blocksClearOfStructure(spec, keel.blocks);
  ASSERT_EQ(clear.size(), 2u);
  EXPECT_EQ(clear[0].id, 2);
  EXPECT_EQ(clear[1].id, 3);

  const DrivenRun run = makeStructureRun(spec, keel);
  EXPECT_EQ(run.blocksRemoved(), 3u);
  EXPECT_EQ(run.world().particles().size(), 2u);
  const WallSpec& pile = run.world().walls()[run.bodyWall()];
  EXPECT_EQ(pile.name, "structure");
  EXPECT_EQ(pile.type, WallType::Ring);
  EXPECT_EQ(pile.inner_radius_m, 0.0);
  EXPECT_EQ(pile.radius_m, 0.4);
  EXPECT_EQ(pile.point_m, Vec3(-0.8, 0.0, 0.0));
  // From below any block of the keel (twice its thickness under the layer) to the layer's top.
  EXPECT_LT(pile.bottom_m, layerUndersideZM(spec.keel) - 2.0 * 0.8);
  EXPECT_EQ(pile.top_m, layerFreeboardM(spec.keel));
  int planes = 0;
  for (const WallSpec& w : run.world().walls())
    planes += w.type == WallType::Plane ? 1 : 0;
  EXPECT_EQ(planes, 5);  // four sides and the layer's underside
}

TEST(StructureKinematics, TheStructureMovesAlongXAtItsVelocityAndStopsAtItsTravel)
{
  const StructureSpec spec = tinySpec();
  DrivenRun run = makeStructureRun(spec, tinyKeel());
  const double dt = run.world().timeStepS();
  for (int k = 0; k < 50; ++k)
    run.step();
  const Vec3 offset = run.world().wallOffsetM(run.bodyWall());
  EXPECT_NEAR(offset.x(), 50 * dt * 0.03, 1e-12);
  EXPECT_EQ(offset.y(), 0.0);
  EXPECT_EQ(offset.z(), 0.0);
  EXPECT_EQ(run.displacementM(), offset.x());
  while (!run.finished())
    run.step();
  EXPECT_NEAR(run.displacementM(), spec.travel_m, 0.03 * dt + 1e-12);
  for (const DrivenSample& s : run.history())
    EXPECT_NEAR(s.displacement_m, 0.03 * s.time_s, 1e-12);
  EXPECT_NEAR(run.history().back().displacement_m, run.displacementM(), 1e-15);
  // The steady mean is over the steps past steady_from_m.
  EXPECT_NEAR(static_cast<double>(run.steadySteps()), (spec.travel_m - spec.steady_from_m) / (0.03 * dt), 2.0);
  EXPECT_GE(run.peakForceN(), run.meanForceN());
  for (const DrivenSample& s : run.history())
    EXPECT_LE(s.force_n, run.peakForceN());
}

TEST(StructureLoad, ABlockAheadPushesBackAgainstTheTravelAndOneBehindDoesNot)
{
  StructureSpec spec = tinySpec();
  spec.keel.form_bonds = false;
  spec.travel_m = 0.08;
  const double r = 0.3, z = layerUndersideZM(spec.keel) - r;  // pressed up against the layer
  // On the travel's line, 5 cm ahead of the structure's face; another 5 cm behind its back.
  Keel keel;
  keel.blocks = { block(0, spec.start_x_m + 0.4 + r + 0.05, 0.0, z), block(1, spec.start_x_m - 0.4 - r - 0.05, 0.0, z) };
  DrivenRun run = makeStructureRun(spec, keel);
  double largest = 0.0, most_along_x = 0.0, most_lateral = 0.0;
  while (!run.finished())
  {
    run.step();
    const Vec3& load = run.world().wallForceN(run.bodyWall());
    largest = std::max(largest, run.forceN());
    most_along_x = std::min(most_along_x, load.x());
    most_lateral = std::max(most_lateral, std::abs(load.y()));
  }
  EXPECT_GT(largest, 10.0);  // the block's friction on the layer is about 60 N
  EXPECT_EQ(run.peakForceN(), largest);
  EXPECT_EQ(most_along_x, -largest);       // the load on the structure points against its travel, +x
  EXPECT_LT(most_lateral, 1e-6 * largest);  // a block on the axis pushes straight back
  const ParticleStore& p = run.world().particles();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.id[i] == 0)
    {
      EXPECT_GT(p.x_m[i].x(), keel.blocks[0].position_m.x() + 0.02);  // pushed ahead
    }
    else
    {
      EXPECT_NEAR(p.x_m[i].x(), keel.blocks[1].position_m.x(), 1e-9);  // left behind, never touched
    }
  }
}

TEST(StructureRuns, TheSameRunOnOneOrTwoThreadsIsTheSameBitForBit)
{
  StructureSpec one = tinySpec();
  one.travel_m = 0.03;
  one.steady_from_m = 0.01;
  StructureSpec two = one;
  two.keel.threads = 2;
  DrivenRun a = makeStructureRun(one, tinyKeel()), b = makeStructureRun(two, tinyKeel());
  while (!a.finished())
    a.step();
  while (!b.finished())
    b.step();
  ASSERT_GT(a.bondsFormed(), 0u);
  ASSERT_EQ(a.history().size(), b.history().size());
  for (std::size_t k = 0; k < a.history().size(); ++k)
  {
    EXPECT_EQ(a.history()[k].force_n, b.history()[k].force_n) << k;
    EXPECT_EQ(a.history()[k].load_n.z(), b.history()[k].load_n.z()) << k;
    EXPECT_EQ(a.history()[k].bonds.broken, b.history()[k].bonds.broken) << k;
  }
  EXPECT_EQ(a.peakForceN(), b.peakForceN());
  EXPECT_EQ(a.meanForceN(), b.meanForceN());
}

TEST(StructureRuns, NeedsABoxDomainAndThePunchNeedsTheCylinder)
{
  StructureSpec spec = tinySpec();
  spec.keel.geometry.domain_box.reset();
  EXPECT_THROW(makeStructureRun(spec, tinyKeel()), std::invalid_argument);
  EXPECT_THROW(makePunchRun(tinySpec().keel, tinyKeel()), std::invalid_argument);
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem::test
{
namespace
{
std::string quickConfig()
{
  return std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml";
}

/// The quick config made shorter for the tests (0.15 m of travel).
const std::vector<std::string> kShort = { "structure.travel_m=0.15", "structure.steady_from_m=0.05" };

TEST(StructureQuick, RunsEndToEndWithItsOutputs)
{
  const CliRun run = runCli("structure", quickConfig(), kShort, "structure_quick");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json s = run.summary();
  for (const char* key : { "peak_horizontal_force_n", "mean_horizontal_force_n", "iso19906_keel_load_n",
                           "displacement_at_peak_m", "bonds_broken", "bond_count_initial", "particle_count",
                           "porosity", "keel_thickness_m", "time_step_s", "steps", "wall_s", "seed", "config" })
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_GT(s["peak_horizontal_force_n"].get<double>(), 0.0);
  EXPECT_GE(s["peak_horizontal_force_n"].get<double>(), s["mean_horizontal_force_n"].get<double>());
  EXPECT_GT(s["bond_count_initial"].get<int>(), s["particle_count"].get<int>());
  // The ISO load is the formula of the inputs the summary states.
  const nlohmann::json& iso = s["iso19906"];
  EXPECT_EQ(iso["cohesion_pa"], 8342.0);
  EXPECT_NEAR(iso["friction_angle_deg"].get<double>(), std::atan(0.5) * 180.0 / kPi, 1e-9);
  KeelLoadInputs in;
  in.keel_thickness_m = s["keel_thickness_m"];
  in.width_m = 1.2;
  in.cohesion_pa = 8342.0;
  in.friction_angle_deg = iso["friction_angle_deg"];
  in.porosity = s["porosity"];
  EXPECT_NEAR(s["iso19906_keel_load_n"].get<double>(), dolgopolovKeelLoad(in).load_n, 1e-6);
  EXPECT_EQ(iso["keel_load_n"], s["iso19906_keel_load_n"]);
  EXPECT_EQ(s["config"]["structure"]["diameter_m"], 1.2);

  const CsvTable f = run.csv("force.csv");
  EXPECT_EQ(f.header, (std::vector<std::string>{ "time_s", "displacement_m", "horizontal_force_n", "lateral_force_n",
                                                 "vertical_force_n", "bonds_intact", "bonds_softening",
                                                 "bonds_broken" }));
  EXPECT_NEAR(f.last()[f.column("displacement_m")], 0.15, 1e-3);
  for (std::size_t r = 0; r < f.rows.size(); ++r)
    EXPECT_LE(f.at(r, "horizontal_force_n"), s["peak_horizontal_force_n"].get<double>() + 1e-6);
  for (const char* file : { "force.png", "bonds_plan.png", "bonds_side.png", "keel.csv", "snapshot_peak_bonds.csv",
                            "particle_properties.csv" })
    EXPECT_TRUE(std::filesystem::exists(run.out_dir + "/" + file)) << file;
}

TEST(StructureQuick, ASavedKeelReproducesTheRun)
{
  const CliRun a = runCli("structure", quickConfig(), kShort, "structure_det_a");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  std::vector<std::string> reuse = kShort;
  reuse.push_back("packing.file=" + a.out_dir + "/keel.csv");
  const CliRun b = runCli("structure", quickConfig(), reuse, "structure_det_b");
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  EXPECT_EQ(readText(a.out_dir + "/force.csv"), readText(b.out_dir + "/force.csv"));
}

/// Runs the quick config with `overrides`, expecting exit 2 and one line naming `key` with `text`.
void expectRejected(const std::string& config, const std::vector<std::string>& overrides, const std::string& key,
                    const std::string& text, const std::string& name)
{
  const CliRun run = runCli("structure", config, overrides, name);
  EXPECT_EQ(run.exit_code, 2) << name << ": " << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(key), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(text), std::string::npos) << text << " not in " << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/force.csv"));
}

TEST(StructureConfig, BadKeysAndValuesAreOneLineNamingTheKeyAndItsRange)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "structure.diametr_m=3", "did you mean 'diameter_m'" },
    { "structure.velocity_mps=.nan", "NaN" },
    { "structure.velocity_mps=2", "[0.0001, 1]" },
    { "structure.velocity_mps=5e-5", "[0.0001, 1]" },  // as the indenter: a run that in practice never ends
    { "structure.diameter_m=6", "(0, 4.11]" },                // the domain is 6 m wide
    { "structure.travel_m=10", "(0, 5.455]" },                // the front stays a block short of the far wall
    { "structure.start_x_m=-5", "[-4.4, 3.455)" },
    { "structure.steady_from_m=0.7", "[0, 0.6)" },
    { "geometry.domain.length_m=0.5", "[1, 200]" },
    { "geometry.domain.width_m=.inf", "[1, 200]" },
    { "iso19906.cohesion_pa=-1", "[0, 1e+07]" },
    { "iso19906.friction_angle_deg=90", "[0, 90)" },
    { "bond.bond_to_indenter=true", "unknown key" },
    { "run.threads=65", "[1, 64]" },
    { "run.time_step_fraction=1e-300", "1e-300 is outside the allowed range [0.0001, 1]" },  // it named the velocity
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
    expectRejected(quickConfig(), { cases[k].first }, cases[k].first.substr(0, cases[k].first.find('=')),
                   cases[k].second, "structure_bad_" + std::to_string(k));
}

TEST(StructureConfig, AMissingKeyIsNamed)
{
  std::ifstream in(quickConfig());
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("velocity_mps:") == std::string::npos)
      text += line + "\n";
  expectRejected(writeTempFile("structure_missing.yaml", text), {}, "structure.velocity_mps",
                 "missing required key: a number in the allowed range [0.0001, 1]", "structure_missing");
}

TEST(StructureConfig, EveryShippedConfigLoads)
{
  for (const auto& entry : std::filesystem::directory_iterator(RIDGE_CONFIG_DIR))
  {
    if (entry.path().extension() != ".yaml" || entry.path().filename().string().rfind("structure", 0) != 0)
      continue;
    const CliRun run = runCli("structure", entry.path().string(),
                              { "geometry.domain.length_m=5", "geometry.domain.width_m=4",
                                "geometry.keel.thickness_m=0.8", "structure.diameter_m=0.8",
                                "structure.start_x_m=-1", "structure.travel_m=0.01", "structure.steady_from_m=0" },
                              "config_" + entry.path().stem().string());
    EXPECT_EQ(run.exit_code, 0) << entry.path() << ": " << run.stderr_text;
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test
