// Issue 13, item 6: a keel file (packing.file) that is truncated, short of rows, holds an absurd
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
}  // namespace
}  // namespace ice_ridge_dem::test
