// The sweep's Slurm job array for real: a one-node cluster (munged, slurmctld, slurmd) started by
// test/support/slurm_one_node.bash, a 2-task array of tiny punches through sbatch, then --collect.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

TEST(SweepOnSlurm, ATwoTaskArrayRunsThroughSbatchAndCollects)
{
  const std::string work = freshDirectory("slurm_one_node");
  const std::string script = std::string(RIDGE_TEST_DATA) + "/../support/slurm_one_node.bash";
  // Beside the work directory (this process's test directory, which freshDirectory created): a
  // fixed /tmp path existed only on machines that had run the tests before.
  const std::string log = work + ".log";
  const std::string cmd = "bash " + script + " " + RIDGE_DEM_BINARY + " " + testData("sweep_slurm.yaml") + " " +
                          work + " >" + log + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(log) << readText(work + "/log/slurmctld.log")
                                         << readText(work + "/log/slurmd.log");
  const CsvTable table = readCsv(work + "/out/runs.csv");
  ASSERT_EQ(table.rows.size(), 2u) << readText(log);
  for (std::size_t r = 0; r < 2; ++r)
  {
    EXPECT_EQ(table.text[r][table.column("status")], "ok") << readText(log);
    EXPECT_GT(table.at(r, "peak_force_n"), 0.0);
  }
  EXPECT_NE(table.at(0, "bond.strength_pa"), table.at(1, "bond.strength_pa"));
  // Slurm ran them: one task log per array task, and both tasks shared the seed's one keel.
  int task_logs = 0;
  for (const auto& entry : fs::directory_iterator(work))
    task_logs += entry.path().filename().string().rfind("slurm-", 0) == 0;
  EXPECT_EQ(task_logs, 2);
  EXPECT_EQ(readText(work + "/out/runs/0000/keel.csv"), readText(work + "/out/keels/seed_1.csv"));
  EXPECT_EQ(readText(work + "/out/runs/0001/keel.csv"), readText(work + "/out/keels/seed_1.csv"));
}
}  // namespace
}  // namespace ice_ridge_dem::test
