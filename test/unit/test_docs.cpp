// The documentation holds together: the README is a short guide from which every doc is reachable,
// every link and picture resolves (anchors included, as GitHub forms them), nothing refers to a
// file outside the repository, and the scene format the docs print is a scene the reader takes.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ice_ridge_dem/config/scene_config.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace ice_ridge_dem;

namespace
{
const fs::path kRoot = fs::canonical(fs::path(RIDGE_CONFIG_DIR) / "..");

std::string readText(const fs::path& path)
{
  return test::readText(path.string());  // test_support's
}

std::vector<std::string> linesOf(const std::string& text)
{
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

/// The anchor GitHub gives a heading: lower case, punctuation dropped (but - and _), spaces as -.
std::string slugOf(const std::string& heading)
{
  std::string slug;
  for (unsigned char c : heading)
  {
    if (std::isalnum(c) || c == '-' || c == '_')
      slug += static_cast<char>(std::tolower(c));
    else if (c == ' ')
      slug += '-';
  }
  return slug;
}

/// The anchors of a markdown file's headings (outside code blocks), duplicates numbered as GitHub does.
std::set<std::string> anchorsOf(const std::string& text)
{
  std::set<std::string> anchors;
  std::map<std::string, int> seen;
  bool in_code = false;
  for (const std::string& line : linesOf(text))
  {
    if (line.rfind("```", 0) == 0)
      in_code = !in_code;
    if (in_code || line.empty() || line[0] != '#')
      continue;
    const std::size_t start = line.find_first_not_of('#');
    if (start == std::string::npos || line[start] != ' ')
      continue;
    const std::string slug = slugOf(line.substr(start + 1));
    const int n = seen[slug]++;
    anchors.insert(n == 0 ? slug : slug + "-" + std::to_string(n));
  }
  return anchors;
}

/// The relative link targets of a markdown file (pictures included), outside code blocks.
std::vector<std::string> linksOf(const std::string& text)
{
  std::vector<std::string> links;
  const std::regex link(R"(\]\(([^)\s]+)\))");
  bool in_code = false;
  for (const std::string& line : linesOf(text))
  {
    if (line.rfind("```", 0) == 0)
      in_code = !in_code;
    if (in_code)
      continue;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), link); it != std::sregex_iterator(); ++it)
    {
      const std::string target = (*it)[1];
      if (target.rfind("http://", 0) != 0 && target.rfind("https://", 0) != 0 && target.rfind("mailto:", 0) != 0)
        links.push_back(target);
    }
  }
  return links;
}

std::vector<fs::path> markdownFiles()
{
  std::vector<fs::path> files{ kRoot / "README.md" };
  for (const auto& entry : fs::directory_iterator(kRoot / "docs"))
    if (entry.path().extension() == ".md")
      files.push_back(entry.path());
  return files;
}
}  // namespace

TEST(Docs, ReadmeIsAShortGuide)
{
  const std::size_t lines = linesOf(readText(kRoot / "README.md")).size();
  EXPECT_LE(lines, 320u) << "the README is a guide; the reference belongs in docs/";
}

TEST(Docs, EveryLinkAndPictureResolvesAnchorsIncluded)
{
  for (const fs::path& file : markdownFiles())
  {
    for (const std::string& target : linksOf(readText(file)))
    {
      const std::size_t hash = target.find('#');
      const std::string path_part = target.substr(0, hash);
      const fs::path resolved = path_part.empty() ? file : file.parent_path() / path_part;
      ASSERT_TRUE(fs::exists(resolved)) << file.filename() << ": a link to " << target << ", which does not exist";
      if (hash != std::string::npos && resolved.extension() == ".md")
      {
        const std::string anchor = target.substr(hash + 1);
        EXPECT_EQ(anchorsOf(readText(resolved)).count(anchor), 1u)
            << file.filename() << ": a link to " << target << ": " << resolved.filename() << " has no heading #"
            << anchor;
      }
    }
  }
}

TEST(Docs, EveryDocIsReachableFromTheReadme)
{
  std::set<fs::path> reached;
  std::vector<fs::path> queue{ fs::canonical(kRoot / "README.md") };
  while (!queue.empty())
  {
    const fs::path file = queue.back();
    queue.pop_back();
    if (!reached.insert(file).second)
      continue;
    for (const std::string& target : linksOf(readText(file)))
    {
      const fs::path linked = file.parent_path() / target.substr(0, target.find('#'));
      if (linked.extension() == ".md" && fs::exists(linked))
        queue.push_back(fs::canonical(linked));
    }
  }
  for (const fs::path& file : markdownFiles())
    EXPECT_EQ(reached.count(fs::canonical(file)), 1u) << file.filename() << " cannot be reached from the README";
}

TEST(Docs, NothingRefersToAFileOutsideTheRepository)
{
  // Assembled from pieces, so that this file does not match itself.
  const std::vector<std::string> outside{ std::string("../") + "shared", std::string("physics") + ".md",
                                          std::string("interface") + ".md", std::string("style") + ".md" };
  const std::set<std::string> text_kinds{ ".md", ".h", ".cpp", ".py", ".yaml", ".bash", ".launch", ".test",
                                          ".cfg", ".msg", ".srv", ".action", ".txt", ".xml", "" };
  int files_read = 0;
  for (const char* folder : { "src", "include", "test", "scripts", "config", "examples", "launch", "docs", "cfg",
                              "msg", "srv", "action", ".ci" })
  {
    if (!fs::exists(kRoot / folder))
      continue;
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / folder))
    {
      if (!entry.is_regular_file() || text_kinds.count(entry.path().extension().string()) == 0 ||
          entry.file_size() > 2'000'000)
        continue;
      const std::string text = readText(entry.path());
      ++files_read;
      for (const std::string& name : outside)
        EXPECT_EQ(text.find(name), std::string::npos) << entry.path() << " refers to " << name;
    }
  }
  for (const char* file : { "README.md", "CMakeLists.txt", "package.xml" })
  {
    const std::string text = readText(kRoot / file);
    for (const std::string& name : outside)
      EXPECT_EQ(text.find(name), std::string::npos) << file << " refers to " << name;
  }
  EXPECT_GT(files_read, 100);
}

TEST(Docs, TheSceneFormatTheDocsPrintIsAScene)
{
  const std::string text = readText(kRoot / "docs" / "scenes.md");
  const std::size_t start = text.find("```yaml\n", text.find("## The format"));
  ASSERT_NE(start, std::string::npos);
  const std::size_t body = start + 8;
  const std::string yaml = text.substr(body, text.find("```", body) - body);
  const fs::path file = fs::temp_directory_path() / "ridge_docs_scene_format.yaml";
  std::ofstream(file) << yaml;
  const SceneConfig scene = loadSceneFile(file.string());
  EXPECT_EQ(scene.particles.size(), 2u);
  EXPECT_EQ(scene.walls.size(), 2u);
  fs::remove(file);
}
