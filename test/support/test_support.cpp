#include "test_support.h"

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/state_io.h"
#include "ice_ridge_dem/engine/world.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace ice_ridge_dem::test
{
namespace fs = std::filesystem;

std::size_t CsvTable::column(const std::string& name) const
{
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name)
      return k;
  throw std::runtime_error("no column " + name);
}

CsvTable CsvTable::where(const std::string& key, double value) const
{
  CsvTable out;
  out.header = header;
  const std::size_t c = column(key);
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r][c] == value)
    {
      out.rows.push_back(rows[r]);
      out.text.push_back(text[r]);
    }
  return out;
}

CsvTable readCsv(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  CsvTable table;
  std::string line;
  bool first = true;
  while (std::getline(in, line))
  {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');)
      cells.push_back(cell);
    if (first)
    {
      table.header = cells;
      first = false;
      continue;
    }
    std::vector<double> values;
    for (const std::string& cell : cells)
    {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      values.push_back(end != cell.c_str() && *end == '\0' ? v : std::nan(""));
    }
    table.rows.push_back(values);
    table.text.push_back(cells);
  }
  return table;
}

nlohmann::json CliRun::summary() const
{
  std::ifstream in(out_dir + "/summary.json");
  return nlohmann::json::parse(in);
}

std::string freshDirectory(const std::string& name)
{
  // One tree per test process: suites of two checkouts (or two runs) may run at once.
  static const fs::path base = fs::temp_directory_path() / ("ice_ridge_dem_tests_" + std::to_string(::getpid()));
  const fs::path dir = base / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void expectOneLineRefusal(const CliRun& run, const std::string& expected)
{
  EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(expected), std::string::npos) << expected << " not in " << run.stderr_text;
}

std::vector<std::pair<std::string, std::string>> directoryContents(const std::string& dir)
{
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() != ".ridge_dem.lock")
      files.emplace_back(entry.path().string(), readText(entry.path().string()));
  std::sort(files.begin(), files.end());
  return files;
}

std::string writeTempFile(const std::string& name, const std::string& text)
{
  const std::string dir = freshDirectory("files_" + name);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

namespace
{
std::string shellQuote(const std::string& s)
{
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

CliRun runRidgeDem(const std::vector<std::string>& args, const std::string& run_name, const std::string& shell_prefix)
{
  CliRun run;
  run.out_dir = freshDirectory(run_name);
  std::string cmd = shell_prefix + shellQuote(ridgeDemBinary());
  for (const std::string& a : args)
    cmd += " " + shellQuote(a);
  const std::string err_path = run.out_dir + "/stderr.txt";
  const std::string out_path = run.out_dir + "/stdout.txt";
  cmd += " 2>" + shellQuote(err_path) + " >" + shellQuote(out_path);
  const int status = std::system(cmd.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.stderr_text = readText(err_path);
  run.stdout_text = readText(out_path);
  return run;
}

namespace
{
int spawnBinary(const std::vector<std::string>& args, const std::string& stderr_path, bool own_group)
{
  std::vector<std::string> argv = { ridgeDemBinary() };
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_args;
  for (std::string& a : argv)
    c_args.push_back(a.data());
  c_args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0)
  {
    if (own_group)
      setpgid(0, 0);
    const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_RDWR);
    dup2(err, 2);
    dup2(null, 1);
    dup2(null, 0);
    execv(c_args[0], c_args.data());
    _exit(127);
  }
  if (own_group)
    setpgid(pid, pid);
  return pid;
}
}  // namespace

int waitForProcess(int pid)
{
  int status = 0;
  if (waitpid(pid, &status, 0) < 0)
    return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int runBinary(const std::vector<std::string>& args, const std::string& stderr_path)
{
  return waitForProcess(spawnBinary(args, stderr_path, false));
}

int startBinaryGroup(const std::vector<std::string>& args, const std::string& stderr_path)
{
  return spawnBinary(args, stderr_path, true);
}

CliRun runCli(const std::string& subcommand, const std::string& input, const std::vector<std::string>& overrides,
              const std::string& run_name)
{
  std::vector<std::string> args = { subcommand, input, "--out", freshDirectory(run_name) };
  for (const std::string& o : overrides)
  {
    args.push_back("--set");
    args.push_back(o);
  }
  return runRidgeDem(args, run_name);
}

std::string shellQuoted(const std::string& text)
{
  return shellQuote(text);
}

std::string ridgeDemBinary()
{
  const char* other = std::getenv("RIDGE_DEM_BINARY");
  return other && *other ? other : RIDGE_DEM_BINARY;
}

std::string testData(const std::string& name)
{
  return std::string(RIDGE_TEST_DATA) + "/" + name;
}

std::string example(const std::string& name)
{
  return std::string(RIDGE_EXAMPLES) + "/" + name;
}

std::string readText(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string savedState(const World& world)
{
  StateWriter out;
  world.saveState(out);
  return out.bytes();
}

void loadSavedState(World& world, const std::string& bytes)
{
  StateReader in(bytes.data(), bytes.size());
  world.loadState(in);
  EXPECT_TRUE(in.atEnd());
}
}  // namespace ice_ridge_dem::test
