// The bad-input gate: every key each config reader reads (recorded by KeyReadLog as it reads the
// shipped configs, so that a key added tomorrow is tried the day it is added) is tried missing,
// misspelt, of the wrong type, NaN, +-inf and just outside its range on each side; each bad file
// must be refused with a ConfigError naming the key. In process, a few seconds.
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/scene_config.h"
#include "ice_ridge_dem/config/structure_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/world.h"
#include "test_support.h"

using namespace ice_ridge_dem;
using namespace ice_ridge_dem::test;

namespace
{
using Loader = std::function<void(const std::string& file)>;

/// The keys `load` reads from `file`, each once (the first read of a path).
std::vector<KeyRead> keysRead(const Loader& load, const std::string& file)
{
  KeyReadLog log;
  load(file);
  std::vector<KeyRead> keys;
  std::set<std::string> seen;
  for (const KeyRead& k : log.reads())
    if (seen.insert(k.path).second)
      keys.push_back(k);
  return keys;
}

/// The node at a dotted path ("run.seed", "particles.0.radius_m"), created when missing.
YAML::Node nodeAt(YAML::Node root, const std::string& path)
{
  std::stringstream parts(path);
  std::string part;
  YAML::Node node = root;
  while (std::getline(parts, part, '.'))
  {
    if (node.IsSequence())
      node.reset(node[std::stoul(part)]);
    else
      node.reset(node[part]);
  }
  return node;
}

/// The parent mapping of a dotted path and the key in it.
std::pair<YAML::Node, std::string> parentOf(YAML::Node root, const std::string& path)
{
  const auto dot = path.rfind('.');
  if (dot == std::string::npos)
    return { root, path };
  return { nodeAt(root, path.substr(0, dot)), path.substr(dot + 1) };
}

/// One bad variant of the file: its name and how it changes the tree.
struct Variant
{
  std::string name;
  std::function<void(YAML::Node&)> change;
};

std::string numberText(double v)
{
  if (std::isnan(v))
    return ".nan";
  if (std::isinf(v))
    return v > 0 ? ".inf" : "-.inf";
  return shortestNumber(v);
}

/// The bad variants of one key, from what its reader allows.
std::vector<Variant> variantsOf(const KeyRead& key)
{
  std::vector<Variant> out;
  const std::string path = key.path;
  const auto set = [path](const std::string& text) {
    return [path, text](YAML::Node& root) {
      auto [parent, name] = parentOf(root, path);
      parent[name] = YAML::Load(text);
    };
  };
  out.push_back({ "misspelt", [path](YAML::Node& root) {
                   auto [parent, name] = parentOf(root, path);
                   if (!parent[name])
                     parent[name + "x"] = 1;  // an optional key the file leaves out: misspelt, added
                   else
                   {
                     parent[name + "x"] = YAML::Clone(parent[name]);
                     parent.remove(name);
                   }
                 } });
  if (key.required)
    out.push_back({ "removed", [path](YAML::Node& root) {
                     auto [parent, name] = parentOf(root, path);
                     parent.remove(name);
                   } });
  switch (key.kind)
  {
    case KeyRead::Kind::Number:
    {
      out.push_back({ "a list", set("[1, 2]") });
      out.push_back({ "a mapping", set("{a: 1}") });
      out.push_back({ "a word", set("abc") });
      out.push_back({ "NaN", set(".nan") });
      if (!key.range.allow_infinity)
        out.push_back({ "+inf", set(".inf") });
      out.push_back({ "-inf", set("-.inf") });
      const Range& r = key.range;
      if (r.lo > -1e308)
        out.push_back({ "below", set(numberText(r.lo_open ? r.lo : std::nextafter(r.lo, -1e308))) });
      if (r.hi < 1e308)
        out.push_back({ "above", set(numberText(r.hi_open ? r.hi : std::nextafter(r.hi, 1e308))) });
      break;
    }
    case KeyRead::Kind::Integer:
      out.push_back({ "a list", set("[1, 2]") });
      out.push_back({ "a fraction", set("1.5") });
      out.push_back({ "NaN", set(".nan") });
      if (key.lo > std::numeric_limits<long>::min())
        out.push_back({ "below", set(std::to_string(key.lo - 1)) });
      if (key.hi < std::numeric_limits<long>::max())
        out.push_back({ "above", set(std::to_string(key.hi + 1)) });
      break;
    case KeyRead::Kind::Boolean:
      out.push_back({ "not a bool", set("maybe") });
      out.push_back({ "a list", set("[true]") });
      break;
    case KeyRead::Kind::Choice:
      out.push_back({ "not a choice", set("nosuch") });
      out.push_back({ "a list", set("[1]") });
      break;
    case KeyRead::Kind::Text:
      out.push_back({ "a list", set("[a, b]") });
      out.push_back({ "a mapping", set("{a: 1}") });
      break;
    case KeyRead::Kind::Vector3:
      out.push_back({ "two numbers", set("[1, 2]") });
      out.push_back({ "a number", set("1") });
      out.push_back({ "a NaN component", set("[0, .nan, 0]") });
      break;
    case KeyRead::Kind::Sequence:
      out.push_back({ "a number", set("5") });
      break;
    case KeyRead::Kind::Map:
      out.push_back({ "a number", set("5") });
      out.push_back({ "a list", set("[1, 2]") });
      break;
  }
  return out;
}

/// Tries every variant of every key `load` reads from `file`; returns the number of bad files tried.
std::size_t tryEveryKey(const Loader& load, const std::string& file, const std::set<std::string>& unbounded_ok)
{
  const std::vector<KeyRead> keys = keysRead(load, file);
  EXPECT_GT(keys.size(), 10u) << file;
  const YAML::Node original = YAML::LoadFile(file);
  const std::string bad_file = freshDirectory("config_gate") + "/bad.yaml";
  std::size_t tried = 0;
  for (const KeyRead& key : keys)
  {
    // A number that may be anything is a key without a range check: each one is named here, by
    // choice (a position, a coordinate); a new one fails until it has a range or is named.
    if (key.kind == KeyRead::Kind::Number && key.range.lo <= -1e308 && key.range.hi >= 1e308)
    {
      EXPECT_TRUE(unbounded_ok.count(key.path)) << file << ": " << key.path << " is read without a range";
    }
    for (const Variant& v : variantsOf(key))
    {
      YAML::Node tree = YAML::Clone(original);
      v.change(tree);
      {
        std::ofstream out(bad_file);
        out << YAML::Dump(tree) << "\n";
      }
      ++tried;
      try
      {
        load(bad_file);
        ADD_FAILURE() << file << ": " << key.path << " " << v.name << " was accepted";
      }
      catch (const ConfigError& e)
      {
        const std::string what = e.what();
        EXPECT_NE(what.find(key.path), std::string::npos)
            << file << ": " << key.path << " " << v.name << ": the message does not name it: " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      }
      catch (const std::exception& e)
      {
        ADD_FAILURE() << file << ": " << key.path << " " << v.name << ": not a ConfigError: " << e.what();
      }
    }
  }
  return tried;
}
}  // namespace

TEST(ConfigGate, EveryPunchKeyIsRefusedBadNamingIt)
{
  for (const char* config : { "punch_quick.yaml", "punch_paper.yaml", "punch_slabs.yaml" })
  {
    const std::size_t tried = tryEveryKey([](const std::string& f) { loadPunchFile(f); },
                                          std::string(RIDGE_CONFIG_DIR) + "/" + config, {});
    EXPECT_GT(tried, 300u) << config;
  }
}

TEST(ConfigGate, EveryStructureKeyIsRefusedBadNamingIt)
{
  for (const std::string& config :
       { std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml", testData("structure_slabs_tiny.yaml") })
  {
    const std::size_t tried = tryEveryKey([](const std::string& f) { loadStructureFile(f); }, config, {});
    EXPECT_GT(tried, 300u) << config;
  }
}

TEST(ConfigGate, EverySceneKeyIsRefusedBadNamingIt)
{
  for (const char* scene :
       { "pair_collision.yaml", "bonded_chain.yaml", "moving_wall.yaml", "floating.yaml", "clump_slab.yaml",
         "clump_bonded_raft.yaml" })
  {
    const std::size_t tried = tryEveryKey([](const std::string& f) { loadSceneFile(f); }, testData(scene), {});
    EXPECT_GT(tried, 30u) << scene;
  }
}

TEST(ConfigGate, SlabBlockKeysAreRefusedWhereTheyDoNotBelong)
{
  struct Bad
  {
    std::string config;
    std::vector<std::string> overrides;
    std::string key, what;
  };
  const std::string slabs = std::string(RIDGE_CONFIG_DIR) + "/punch_slabs.yaml";
  const std::string spheres = std::string(RIDGE_CONFIG_DIR) + "/punch_paper.yaml";
  const std::vector<Bad> cases = {
    { slabs, { "geometry.keel.radius_min_m=0.3" }, "geometry.keel.radius_min_m", "packing.slab" },
    { slabs, { "packing.slab.length_ratio_max=3.5" }, "packing.slab.length_ratio_max", "range" },
    { slabs, { "packing.slab.width_ratio_max=2.5" }, "packing.slab.width_ratio_max", "range" },
    { slabs, { "packing.slab.members_along_width=4" }, "packing.slab.members_along_width", "range" },
    { slabs, { "packing.slab.thickness_max_m=3.0" }, "packing.slab.thickness_max_m", "range" },
    { slabs, { "packing.slab.members_along_length=16", "packing.slab.thickness_max_m=2.0", "packing.slab.length_ratio_max=16" },
      "packing.slab.length_ratio_max",
      "half the domain's width" },
    { slabs, { "packing.block_shape=cube" }, "packing.block_shape", "sphere" },
    // The size guard counts a slab keel's spheres: 4258 slabs of 6 are 25 548 spheres.
    { slabs, { "packing.max_blocks=10000" }, "geometry.keel", "of 6 spheres each" },
    { spheres, { "packing.slab={thickness_min_m: 0.3}" }, "packing.slab", "block_shape: slab" },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE("case " + std::to_string(k) + ": " + cases[k].overrides.back());
    try
    {
      loadPunchFile(cases[k].config, cases[k].overrides);
      ADD_FAILURE() << "accepted";
    }
    catch (const ConfigError& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find(cases[k].key), std::string::npos) << what;
      EXPECT_NE(what.find(cases[k].what), std::string::npos) << what;
    }
  }
  // A structure on slab blocks loads; its sphere radius keys are refused there too.
  const StructureConfig structure = loadStructureFile(testData("structure_slabs_tiny.yaml"));
  ASSERT_TRUE(structure.spec.keel.slab_blocks.has_value());
  EXPECT_EQ(structure.spec.keel.slab_blocks->membersPerSlab(), 6);
  try
  {
    loadStructureFile(testData("structure_slabs_tiny.yaml"), { "geometry.keel.radius_max_m=0.4" });
    ADD_FAILURE() << "accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("geometry.keel.radius_max_m"), std::string::npos) << e.what();
  }
}

TEST(ConfigGate, TheSortKeyReachesTheWorld)
{
  // When the World sorts its particles again (WorldSettings::resort_gap_factor) is a key of a
  // scene's solver section and of a run section; 0 turns the sorts off, absent it is the World's 2.
  EXPECT_EQ(loadSceneFile(testData("pair_collision.yaml")).world.resort_gap_factor, WorldSettings().resort_gap_factor);
  const std::string punch = std::string(RIDGE_CONFIG_DIR) + "/punch_quick.yaml";
  EXPECT_EQ(loadPunchFile(punch).spec.resort_gap_factor, WorldSettings().resort_gap_factor);
  for (double factor : { 0.0, 1.1, 5.0, 1000.0 })
  {
    const std::string value = shortestNumber(factor);
    EXPECT_EQ(loadSceneFile(testData("pair_collision.yaml"), { "solver.resort_gap_factor=" + value })
                  .world.resort_gap_factor,
              factor);
    const PunchSpec spec = loadPunchFile(punch, { "run.resort_gap_factor=" + value }).spec;
    EXPECT_EQ(spec.resort_gap_factor, factor);
    EXPECT_EQ(keelWorldSettings(spec, { ParticleSpec() }, {}).resort_gap_factor, factor);  // what its World gets
    const std::string structure = std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml";
    EXPECT_EQ(loadStructureFile(structure, { "run.resort_gap_factor=" + value }).spec.keel.resort_gap_factor, factor);
  }
}
