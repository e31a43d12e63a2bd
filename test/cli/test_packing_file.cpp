// Issue 13, item 6 (and issue 27 for slab keels): a keel file (packing.file) that is truncated, short of rows, holds an absurd
// position, an extra column, a malformed number or two blocks at one centre is bad input: exit 2,
// one line naming packing.file, the file and its line; nothing is run. Each of these was accepted
// (or was exit 3, "non-finite position") before.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
std::string tinyConfig()
{
  return testData("punch_tiny.yaml");
}

/// The lines of a keel packed from the tiny config (header first), packed once for all cases.
const std::vector<std::string>& goodKeelLines()
{
  static const std::vector<std::string> lines = [] {
    const CliRun run = runCli("punch", tinyConfig(), { "run.final_displacement_m=0.001" }, "keel_file_source");
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    std::vector<std::string> out;
    std::istringstream in(readText(run.out_dir + "/keel.csv"));
    for (std::string line; std::getline(in, line);)
      out.push_back(line);
    return out;
  }();
  return lines;
}

std::string joined(const std::vector<std::string>& lines)
{
  std::string text;
  for (const std::string& line : lines)
    text += line + "\n";
  return text;
}

struct BadKeel
{
  std::string name;
  std::string text;     ///< the file's content
  std::string expect;   ///< must appear in the message (the line and what is wrong)
};

TEST(PackingFile, AGoodKeelFileIsAccepted)
{
  const std::string file = writeTempFile("good_keel.csv", joined(goodKeelLines()));
  const CliRun run = runCli("punch", tinyConfig(), { "packing.file=" + file, "run.final_displacement_m=0.001" },
                            "keel_file_good");
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
}

TEST(PackingFile, BadKeelFilesAreBadInputNamingTheLine)
{
  std::vector<std::string> lines = goodKeelLines();
  ASSERT_GE(lines.size(), 10u);
  const std::string good = joined(lines);
  const auto with_line = [&](std::size_t k, const std::string& replacement) {
    std::vector<std::string> changed = lines;
    changed[k] = replacement;
    return joined(changed);
  };
  const auto cells = [&](std::size_t k) {
    std::vector<std::string> out;
    std::stringstream row(lines[k]);
    for (std::string cell; std::getline(row, cell, ',');)
      out.push_back(cell);
    return out;
  };
  const std::vector<std::string> row3 = cells(3);
  const std::size_t n = lines.size() - 1;  // blocks
  std::vector<std::string> first_four(lines.begin(), lines.begin() + 5);
  std::vector<std::string> gap = lines;
  gap.erase(gap.begin() + 5);
  const std::string last = lines.back();
  const std::vector<BadKeel> cases = {
    // The last number cut short (a partial write): the file ends inside its line.
    { "truncated", good.substr(0, good.size() - 3), "line " + std::to_string(n + 1) + ": the file ends inside a line" },
    { "four_rows", joined(first_four), "blocks make a keel" },
    { "row_missing", joined(gap), "rows are missing" },
    { "deep", with_line(3, row3[0] + "," + row3[1] + "," + row3[2] + "," + row3[3] + ",-1000"),
      "line 4: block " + row3[0] + " at z = -1000 m lies more than twice geometry.keel.thickness_m" },
    { "extra_column", with_line(6, lines[6] + ",7"), "line 7: expected 5 columns id,radius_m,x_m,y_m,z_m, found 6" },
    { "bad_number", with_line(2, lines[2] + "e"), "line 3: '" },
    { "coincident", good + std::to_string(n) + lines[3].substr(lines[3].find(',')) + "\n",
      "line " + std::to_string(n + 2) + ": block " + std::to_string(n) + " overlaps block " + row3[0] + " (line 4)" },
    { "far_away", with_line(3, row3[0] + "," + row3[1] + ",2e9," + row3[3] + "," + row3[4]),
      "line 4: a coordinate is outside the allowed range" },
    { "nan", with_line(3, row3[0] + "," + row3[1] + ",nan," + row3[3] + "," + row3[4]),
      "line 4: 'nan' is not a finite number" },
    { "empty", "", "line 1: expected the header" },
  };
  for (const BadKeel& bad : cases)
  {
    SCOPED_TRACE(bad.name);
    const std::string file = writeTempFile("keel_" + bad.name + ".csv", bad.text);
    const CliRun run = runCli("punch", tinyConfig(), { "packing.file=" + file }, "keel_file_" + bad.name);
    EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << "one line: " << run.stderr_text;
    for (const std::string& text : { std::string("packing.file"), file, bad.expect })
      EXPECT_NE(run.stderr_text.find(text), std::string::npos) << "'" << text << "' not in: " << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/force.csv")) << "a rejected keel must not run";
  }
}

// ---- A keel of slab blocks (slabs.csv) ----

/// The tiny slab punch and the lines of its slabs.csv, run once for all cases.
struct SlabSource
{
  CliRun run;
  std::vector<std::string> lines;
};

const SlabSource& slabSource()
{
  static const SlabSource source = [] {
    SlabSource out;
    out.run = runCli("punch", testData("punch_slabs_tiny.yaml"), { "run.final_displacement_m=0.05" }, "slab_file_source");
    EXPECT_EQ(out.run.exit_code, 0) << out.run.stderr_text;
    std::istringstream in(readText(out.run.out_dir + "/slabs.csv"));
    for (std::string line; std::getline(in, line);)
      out.lines.push_back(line);
    return out;
  }();
  return source;
}

TEST(PackingFile, ASlabKeelReadBackRunsTheSameRunToTheBit)
{
  // slabs.csv holds each slab's pose and its members' offsets: the run on the file is the run on
  // the packing (the same mass properties, the same bonds, the same force.csv).
  const SlabSource& source = slabSource();
  ASSERT_GT(source.lines.size(), 20u);
  const std::string file = writeTempFile("slabs_good.csv", joined(source.lines));
  const CliRun again = runCli("punch", testData("punch_slabs_tiny.yaml"),
                              { "packing.file=" + file, "run.final_displacement_m=0.05" }, "slab_file_again");
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_NE(again.stderr_text.find("(loaded"), std::string::npos) << again.stderr_text;
  EXPECT_EQ(readText(again.out_dir + "/force.csv"), readText(source.run.out_dir + "/force.csv"));
  EXPECT_EQ(readText(again.out_dir + "/slabs.csv"), readText(source.run.out_dir + "/slabs.csv"));
}

TEST(PackingFile, BadSlabKeelFilesAreBadInputNamingTheLine)
{
  const std::vector<std::string>& lines = slabSource().lines;
  ASSERT_GT(lines.size(), 20u);
  const std::string good = joined(lines);
  const auto cells = [&](std::size_t k) {
    std::vector<std::string> out;
    std::stringstream row(lines[k]);
    for (std::string cell; std::getline(row, cell, ',');)
      out.push_back(cell);
    return out;
  };
  const auto row = [](const std::vector<std::string>& c) {
    std::string text;
    for (std::size_t k = 0; k < c.size(); ++k)
      text += (k ? "," : "") + c[k];
    return text;
  };
  const auto with_line = [&](std::size_t k, const std::string& replacement) {
    std::vector<std::string> changed = lines;
    changed[k] = replacement;
    return joined(changed);
  };
  std::vector<std::string> moved = cells(3), turned = cells(3), renumbered = cells(8), far = cells(3);
  moved[3] = std::to_string(std::stod(moved[3]) + 0.01);  // the centre alone, not the offset
  turned[12] = "0.5";                                      // a pose unlike its slab's first row
  renumbered[0] = "7";                                     // a slab id out of order
  far[6] = "500";                                          // an offset out of range
  std::vector<std::string> first_slabs(lines.begin(), lines.begin() + 13);  // two slabs of six
  const std::vector<BadKeel> cases = {
    { "truncated", good.substr(0, good.size() - 3), "the file ends inside a line" },
    { "moved_centre", with_line(3, row(moved)), "line 4: the centre x_m,y_m,z_m is not where the slab's pose puts" },
    { "two_poses", with_line(3, row(turned)), "line 4: " },
    { "slab_order", with_line(8, row(renumbered)), "line 9: slab_id 7 is not the next slab" },
    { "far_offset", with_line(3, row(far)), "line 4: an offset is outside the allowed range" },
    { "two_slabs", joined(first_slabs), "slabs make a keel" },
    { "sphere_header", "id,radius_m,x_m,y_m,z_m\n", "line 1: expected the header slab_id," },
  };
  for (const BadKeel& bad : cases)
  {
    SCOPED_TRACE(bad.name);
    const std::string file = writeTempFile("slabs_" + bad.name + ".csv", bad.text);
    const CliRun run = runCli("punch", testData("punch_slabs_tiny.yaml"), { "packing.file=" + file }, "slab_file_" + bad.name);
    EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << "one line: " << run.stderr_text;
    for (const std::string& text : { std::string("packing.file"), file, bad.expect })
      EXPECT_NE(run.stderr_text.find(text), std::string::npos) << "'" << text << "' not in: " << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/force.csv")) << "a rejected keel must not run";
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test
