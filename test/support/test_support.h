#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ice_ridge_dem
{
class World;
}

namespace ice_ridge_dem::test
{
/// The world's whole state as World::saveState writes it (a checkpoint's engine part).
std::string savedState(const World& world);
/// Loads a savedState into `world` and expects every byte read.
void loadSavedState(World& world, const std::string& bytes);

/// A CSV file read as columns of numbers (non-numeric cells read as NaN).
struct CsvTable
{
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::vector<std::string>> text;

  std::size_t column(const std::string& name) const;
  /// Rows whose `key` column equals `value`.
  CsvTable where(const std::string& key, double value) const;
  double at(std::size_t row, const std::string& name) const { return rows.at(row).at(column(name)); }
  const std::vector<double>& last() const { return rows.back(); }
};

CsvTable readCsv(const std::string& path);

/// Result of running the real ridge_dem binary.
struct CliRun
{
  int exit_code = -1;
  std::string out_dir;
  std::string stderr_text;
  std::string stdout_text;
  CsvTable csv(const std::string& name) const { return readCsv(out_dir + "/" + name); }
  nlohmann::json summary() const;
};

/// A fresh, empty directory under the build's temporary area.
std::string freshDirectory(const std::string& name);
/// Writes `text` to a file in a fresh directory and returns its path.
std::string writeTempFile(const std::string& name, const std::string& text);
/// Runs `ridge_dem ARGS...` through the shell, with `shell_prefix` before it (e.g. "ulimit -f 8; "),
/// stdout and stderr captured in a fresh directory `run_name`, which is also out_dir.
CliRun runRidgeDem(const std::vector<std::string>& args, const std::string& run_name,
                   const std::string& shell_prefix = "");
/// `text` quoted for the shell.
std::string shellQuoted(const std::string& text);
/// Runs `ridge_dem SUBCOMMAND INPUT --out DIR [--set ...]` with the given overrides.
CliRun runCli(const std::string& subcommand, const std::string& input, const std::vector<std::string>& overrides,
              const std::string& run_name);
/// Runs the real ridge_dem with exactly these arguments (no shell between), stderr captured in
/// `stderr_path`; returns its exit code (-1 when it did not exit normally).
int runBinary(const std::vector<std::string>& args, const std::string& stderr_path);
/// Starts ridge_dem with these arguments in a process group of its own (stderr to `stderr_path`);
/// returns the group's id, to kill with kill(-id, SIGKILL) and reap with waitForProcess.
int startBinaryGroup(const std::vector<std::string>& args, const std::string& stderr_path);
int waitForProcess(int pid);
/// The ridge_dem binary the CLI tests run: this build's, or $RIDGE_DEM_BINARY when set (to show
/// that a test fails on an older build).
std::string ridgeDemBinary();
/// The one line a refused command prints: exit 2, a single line on stderr holding `expected`.
void expectOneLineRefusal(const CliRun& run, const std::string& expected);
/// Every regular file under `dir` (the lock file aside) with its contents, sorted: to show that a
/// refused or failed command changed nothing.
std::vector<std::pair<std::string, std::string>> directoryContents(const std::string& dir);
/// Path of a file in test/data.
std::string testData(const std::string& name);
/// Path of a file in examples/.
std::string example(const std::string& name);
std::string readText(const std::string& path);
}  // namespace ice_ridge_dem::test
