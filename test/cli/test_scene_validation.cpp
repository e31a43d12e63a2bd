// Bad scenes are rejected by the real CLI with exit 2 and one line naming the file, the key and
// what is allowed; nothing is run.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
struct BadScene
{
  std::vector<std::string> overrides;
  std::string key;       ///< must appear in the message
  std::string allowed;   ///< must appear too (the allowed range or what is wrong)
};

void expectRejected(const CliRun& run, const std::string& file, const BadScene& bad)
{
  EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
  std::string text = run.stderr_text;
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.find('\n'), text.size() - 1) << "expected one line, got: " << text;
  EXPECT_NE(text.find(file), std::string::npos) << text;
  EXPECT_NE(text.find(bad.key), std::string::npos) << "key " << bad.key << " not named in: " << text;
  EXPECT_NE(text.find(bad.allowed), std::string::npos) << "'" << bad.allowed << "' not in: " << text;
  EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/particles.csv")) << "a rejected scene must not run";
}

/// Runs pair_collision.yaml with each case's overrides; each must be rejected.
void expectEachRejected(const std::vector<BadScene>& cases, const std::string& run_prefix)
{
  const std::string file = testData("pair_collision.yaml");
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE("case " + std::to_string(k) + ": " + cases[k].overrides.back());
    expectRejected(runCli("scene", file, cases[k].overrides, run_prefix + "_" + std::to_string(k)), file, cases[k]);
  }
}

TEST(SceneValidation, BadValuesAreRejectedWithTheirKeyAndRange)
{
  const std::vector<BadScene> cases = {
    { { "material.poisson_ratio=0.5" }, "material.poisson_ratio", "[0, 0.5)" },
    { { "material.poisson_ratio=-0.1" }, "material.poisson_ratio", "[0, 0.5)" },
    { { "material.restitution=0" }, "material.restitution", "(0, 1]" },
    { { "material.restitution=1.2" }, "material.restitution", "(0, 1]" },
    { { "material.density_kgpm3=-920" }, "material.density_kgpm3", "(0, 100000]" },
    { { "material.youngs_modulus_pa=-2.7e9" }, "material.youngs_modulus_pa", "(0, 1e+13]" },
    { { "material.youngs_modulus_pa=.nan" }, "material.youngs_modulus_pa", "NaN" },
    { { "material.youngs_modulus_pa=.inf" }, "material.youngs_modulus_pa", "(0, 1e+13]" },  // only walls may be rigid
    { { "material.friction=-0.5" }, "material.friction", "[0, 10]" },
    { { "particles.0.radius_m=-0.35" }, "particles.0.radius_m", "[0.0001, 100]" },
    { { "particles.1.radius_m=0" }, "particles.1.radius_m", "[0.0001, 100]" },
    { { "particles.0.position_m=[0, .nan, 0]" }, "particles.0.position_m", "NaN" },
    { { "particles.0.position_m=[0, 0]" }, "particles.0.position_m", "three numbers" },
    { { "duration_s=abc" }, "duration_s", "expected a number" },
    { { "duration_s=-1" }, "duration_s", "> 0" },
    { { "time_step_s=0" }, "time_step_s", "(0, 1]" },
    { { "time_step_fraction=1.5" }, "time_step_fraction", "[0.0001, 1]" },
    { { "output_interval_s=1e-9" }, "output_interval_s", "at least the time step" },
    { { "water.density_kgpm3=0" }, "water.density_kgpm3", "(0, 100000]" },
    { { "water.drag_coefficient=-1" }, "water.drag_coefficient", "[0, 100]" },
    { { "material.densty_kgpm3=900" }, "material.densty_kgpm3", "did you mean 'density_kgpm3'" },
    { { "duration=0.1" }, "duration", "did you mean 'duration_s'" },
    { { "particles.0.radius=0.3" }, "particles.0.radius", "unknown key" },
    { { "particles.1.id=0" }, "particles.1.id", "already used" },
    { { "particles.0.id=-3" }, "particles.0.id", "[0, 2147483647]" },
    { { "particles.0.kinematic=yes please" }, "particles.0.kinematic", "true or false" },
    { { "particles.0.velocity_schedule=[{until_s: 1, velocity_mps: [0, 0, 0]}]" },
      "particles.0.velocity_schedule", "only a kinematic particle" },
    { { "particles.0.kinematic=true", "particles.0.velocity_schedule=[{until_s: 0.02, velocity_mps: [0, 0, 0]}, "
                                      "{until_s: 0.01, velocity_mps: [0, 0, 0]}]" },
      "particles.0.velocity_schedule.1.until_s", "> 0.02" },
    { { "particles.0.kinematic=true", "particles.1.kinematic=true", "particles.1.position_m=[0.2, 0, 0]" },
      "particles.1.position_m", "kinematic bodies must not overlap" },
    { { "particles.1.position_m=[-0.1, 0, 0]" }, "particles.1.position_m", "at most 10 %" },
    { { "walls=[{type: sphere}]" }, "walls.0.type", "plane | cylinder | ring" },
    { { "walls=[{type: plane, point_m: [0, 0, 0], normal: [0, 0, 0]}]" }, "walls.0.normal", "non-zero" },
    { { "walls=[{type: cylinder, axis_point_m: [0, 0, 0], radius_m: -2}]" }, "walls.0.radius_m", "(0, 100000]" },
    { { "walls=[{type: plane, point_m: [0, 0, -1], material: {restitution: 2}}]" },
      "walls.0.material.restitution", "(0, 1]" },
    { { "walls=[{type: ring, axis_point_m: [0, 0, 0], outer_radius_m: 2, bottom_m: 0, top_m: -1}]" },
      "walls.0.top_m", "(0, 100000]" },
    { { "walls=[{type: ring, axis_point_m: [0, 0, 0], inner_radius_m: 3, outer_radius_m: 2, bottom_m: 0, top_m: 1}]" },
      "walls.0.outer_radius_m", "(3, 100000]" },
    { { "solver.skin_m=-0.01" }, "solver.skin_m", "(0, 1]" },
    { { "solver.threads=0" }, "solver.threads", "[1, 64]" },
    { { "solver.threads=65" }, "solver.threads", "[1, 64]" },
    { { "solver.work_chunks=257" }, "solver.work_chunks", "[1, 256]" },
    { { "solver.resort_gap_factor=1.05" }, "solver.resort_gap_factor", "1.05 is not 0 (never sort again) or in [1.1, 1000]" },
    { { "solver.resort_gap_factor=-1" }, "solver.resort_gap_factor", "-1 is outside the allowed range [0, 1000]" },
    { { "solver.resort_gap_factor=.nan" }, "solver.resort_gap_factor", "NaN" },
    { { "particles=[]" }, "particles", "at least one particle" },
    { { "gravity_mps2=down" }, "gravity_mps2", "three numbers" },
  };
  expectEachRejected(cases, "bad");
}

// Issue 13, items 1, 3 and 7: values that used to run (one step of an overflowed step count, "done
// 1 steps", exit 0), crash (exit 1, "cannot create std::vector larger than max_size()") or blow up
// (exit 3) are bad input naming their key and the allowed range.
TEST(SceneValidation, AbsurdMagnitudesAreBadInputNamingTheKey)
{
  const std::vector<BadScene> cases = {
    { { "duration_s=1e16" }, "duration_s", "more than the 1e+10" },
    { { "time_step_s=1e-150" }, "duration_s", "(time_step_s) is 1e+149 steps" },
    { { "material.density_kgpm3=1e-300" }, "duration_s", "material.density_kgpm3" },
    { { "material.youngs_modulus_pa=1e300" }, "material.youngs_modulus_pa", "(0, 1e+13]" },
    { { "particles.0.position_m=[0, 0, 2e9]" }, "particles.0.position_m", "[-100000, 100000]" },
    { { "particles.0.position_m=[1e308, 0, 0]" }, "particles.0.position_m", "[-100000, 100000]" },
    { { "particles.0.velocity_mps=[1e308, 0, 0]" }, "particles.0.velocity_mps", "speed 1e+308 m/s is above solver.max_speed_mps" },
    { { "particles.1.velocity_mps=[0, 2e9, 0]" }, "particles.1.velocity_mps", "above solver.max_speed_mps = 100" },
    { { "particles.0.angular_velocity_radps=[0, 0, 1e308]" }, "particles.0.angular_velocity_radps",
      "surface speed" },
    { { "gravity_mps2=[0, 0, 1e308]" }, "gravity_mps2", "[-1000, 1000]" },
    { { "gravity_mps2=[2e9, 0, 0]" }, "gravity_mps2", "[-1000, 1000]" },
    { { "particles.0.external_force_n=[1e308, 0, 0]" }, "particles.0.external_force_n", "[-1e+12, 1e+12]" },
    { { "particles.0.radius_m=1e-300" }, "particles.0.radius_m", "[0.0001, 100]" },
    { { "solver.max_speed_mps=1e300" }, "solver.max_speed_mps", "(0, 10000]" },
    { { "solver.skin_m=1e300" }, "solver.skin_m", "(0, 1]" },
    { { "water={level_m: 1e308}" }, "water.level_m", "[-100000, 100000]" },
    { { "walls=[{type: plane, point_m: [0, 0, -5], velocity_mps: [0, 0, 1e308]}]" }, "walls.0.velocity_mps",
      "solver.max_speed_mps" },
    { { "walls=[{type: cylinder, axis_point_m: [0, 0, 0], radius_m: 1e308}]" }, "walls.0.radius_m",
      "(0, 100000]" },
    // A particle behind a wall, or deep in it, is named (it used to stop with exit 3, "moves at 4622 m/s").
    { { "walls=[{type: plane, point_m: [0, 0, 1], normal: [0, 0, 1]}]" }, "particles.0.position_m",
      "lies outside wall 0 ('plane')" },
    { { "walls=[{type: plane, point_m: [0, 0, 0.2], normal: [0, 0, -1]}]" }, "particles.0.position_m",
      "overlaps wall 0 ('plane') by 0.15 m" },
    { { "walls=[{type: cylinder, axis_point_m: [0, 0, 0], axis: [0, 0, 1], radius_m: 0.6}]" },
      "particles.0.position_m", "overlaps wall 0 ('cylinder')" },
  };
  expectEachRejected(cases, "absurd");
}

TEST(SceneValidation, BrokenFilesAreRejected)
{
  const std::string missing_key = writeTempFile("no_duration.yaml", "output_interval_s: 0.01\nparticles:\n"
                                                                    "  - {id: 0, radius_m: 0.3, position_m: [0, 0, 0]}\n");
  expectRejected(runCli("scene", missing_key, {}, "bad_missing"), missing_key,
                 { {}, "duration_s", "missing required key" });
  const std::string syntax = writeTempFile("syntax.yaml", "duration_s: [0.1\nparticles: {\n");
  expectRejected(runCli("scene", syntax, {}, "bad_syntax"), syntax, { {}, "syntax.yaml", "YAML syntax error" });
  const std::string nowhere = "/nonexistent/scene.yaml";
  expectRejected(runCli("scene", nowhere, {}, "bad_nofile"), nowhere, { {}, "scene.yaml", "cannot open" });
  const std::string list = writeTempFile("list.yaml", "- 1\n- 2\n");
  expectRejected(runCli("scene", list, {}, "bad_list"), list, { {}, "(top level)", "expected a mapping" });
  // Issue 13, item 3: a key that is a list, and a directory, used to be exit 1 ("bad conversion",
  // "basic_filebuf::underflow").
  const std::string list_key = writeTempFile("list_key.yaml", "duration_s: 0.1\n[a, b]: 3\n");
  expectRejected(runCli("scene", list_key, {}, "bad_list_key"), list_key,
                 { {}, "(top level)", "line 2: a key must be a plain name, found a list" });
  const std::string nested_list_key =
      writeTempFile("nested_list_key.yaml", readText(testData("pair_collision.yaml")) + "water: {[1, 2]: 3}\n");
  expectRejected(runCli("scene", nested_list_key, {}, "bad_nested_list_key"), nested_list_key,
                 { {}, "water", "a key must be a plain name" });
  const std::string directory = testData("");
  expectRejected(runCli("scene", directory, {}, "bad_directory"), directory, { {}, "", "is a directory" });
}

// Issue 13, item 4: yaml-cpp keeps the first of two equal keys; the loader rejects the second,
// naming both lines, at any depth and in an override's value.
TEST(SceneValidation, DuplicateKeysAreRejectedWithBothLines)
{
  const std::string top = writeTempFile("duplicate_top.yaml", readText(testData("pair_collision.yaml")) +
                                                                 "duration_s: 5.0\n");
  expectRejected(runCli("scene", top, {}, "bad_duplicate_top"), top,
                 { {}, "duration_s", "duplicate key (lines 2 and 10)" });
  const std::string nested = writeTempFile(
      "duplicate_nested.yaml", "duration_s: 0.1\noutput_interval_s: 0.1\nmaterial:\n  restitution: 0.5\n"
                               "  friction: 0.3\n  restitution: 0.9\nparticles:\n"
                               "  - {id: 0, radius_m: 0.3, position_m: [0, 0, 0]}\n");
  expectRejected(runCli("scene", nested, {}, "bad_duplicate_nested"), nested,
                 { {}, "material.restitution", "duplicate key (lines 4 and 6)" });
  const std::string in_list = writeTempFile(
      "duplicate_in_list.yaml", "duration_s: 0.1\noutput_interval_s: 0.1\nparticles:\n"
                                "  - {id: 0, radius_m: 0.3, position_m: [0, 0, 0], radius_m: 0.5}\n");
  expectRejected(runCli("scene", in_list, {}, "bad_duplicate_in_list"), in_list,
                 { {}, "particles.0.radius_m", "duplicate key" });
  const std::string file = testData("pair_collision.yaml");
  expectRejected(runCli("scene", file, { "material={restitution: 0.5, restitution: 0.9}" }, "bad_duplicate_set"),
                 file, { {}, "material.restitution", "duplicate key" });
}

TEST(SceneValidation, MalformedOverridesAreRejected)
{
  const std::string file = testData("pair_collision.yaml");
  expectRejected(runCli("scene", file, { "no_equals_sign" }, "bad_set1"), file,
                 { {}, "no_equals_sign", "key.path=value" });
  expectRejected(runCli("scene", file, { "particles.5.radius_m=0.3" }, "bad_set2"), file,
                 { {}, "particles.5.radius_m", "not an index" });
  // Issue 13, item 3: an index beyond size_t was exit 1, "stoul".
  expectRejected(runCli("scene", file, { "particles.99999999999999999999999.radius_m=1" }, "bad_set3"), file,
                 { {}, "particles.99999999999999999999999.radius_m", "not an index of the list (size 2)" });
  expectRejected(runCli("scene", file, { "particles.99999999999999999999999=1" }, "bad_set4"), file,
                 { {}, "particles.99999999999999999999999", "not an index of the list (size 2)" });
}

TEST(SceneValidation, ARigidWallIsAllowed)
{
  const CliRun run = runCli("scene", testData("resting_on_wall.yaml"), { "duration_s=0.01" }, "rigid_ok");
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
}
}  // namespace
}  // namespace ice_ridge_dem::test
