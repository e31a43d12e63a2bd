#include "ice_ridge_dem/config/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <yaml-cpp/depthguard.h>

#include "ice_ridge_dem/engine/file_read.h"

namespace ice_ridge_dem
{
namespace
{
std::string formatNumber(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

std::size_t editDistance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      const std::size_t up = row[j];
      row[j] = std::min({ row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1) });
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// Edits (insertions, deletions, substitutions, swaps of two neighbours) from a to b: the typos
/// of a key that was meant and not found.
std::size_t typoDistance(const std::string& a, const std::string& b)
{
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i)
    d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j)
    d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      d[i][j] = std::min({ d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1) });
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// A list index written as decimal digits, or nothing (also when it does not fit a size_t).
std::optional<std::size_t> parseIndex(const std::string& text)
{
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, value);
  if (text.empty() || r.ec != std::errc() || r.ptr != end)
    return std::nullopt;
  return value;
}

std::string describeNode(const YAML::Node& node)
{
  if (node.IsScalar())
    return "'" + node.Scalar() + "'";
  if (node.IsSequence())
    return "a list";
  if (node.IsMap())
    return "a mapping";
  return "nothing";
}
/// Rejects what yaml-cpp accepts but a config must not hold, in every mapping of the tree: a key
/// that is not a plain scalar (a list or a mapping), and a key given twice (yaml-cpp would keep the
/// first silently).
void checkKeys(const YAML::Node& node, const std::string& file, const std::string& path)
{
  const auto child = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (node.IsSequence())
  {
    for (std::size_t k = 0; k < node.size(); ++k)
      checkKeys(node[k], file, child(std::to_string(k)));
    return;
  }
  if (!node.IsMap())
    return;
  std::map<std::string, int> first_line;
  for (const auto& entry : node)
  {
    const int line = entry.first.Mark().line + 1;
    if (!entry.first.IsScalar())
      throw ConfigError(file, path.empty() ? std::string("(top level)") : path,
                        "line " + std::to_string(line) + ": a key must be a plain name, found " +
                            describeNode(entry.first));
    const std::string key = entry.first.Scalar();
    const auto [it, inserted] = first_line.emplace(key, line);
    if (!inserted)
      throw ConfigError(file, child(key), "duplicate key (lines " + std::to_string(it->second) + " and " +
                                              std::to_string(line) + "); a key may appear only once");
    checkKeys(entry.second, file, child(key));
  }
}
}  // namespace

ConfigError::ConfigError(const std::string& file, const std::string& key, const std::string& what)
  : std::runtime_error(file + ": " + (key.empty() ? std::string() : key + ": ") + what)
{
}

bool Range::contains(double v) const
{
  if (std::isinf(v))
    return allow_infinity && v > 0.0;
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  return above_lo && below_hi;
}

std::string Range::describe() const
{
  if (lo <= -1e308 && hi >= 1e308)
    return "any finite number";
  if (hi >= 1e308)
    return lo_open ? "> " + formatNumber(lo) : ">= " + formatNumber(lo);
  if (lo <= -1e308)
    return hi_open ? "< " + formatNumber(hi) : "<= " + formatNumber(hi);
  return std::string(lo_open ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + (hi_open ? ")" : "]");
}

std::string yamlParseError(const YAML::Exception& e)
{
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e))
    return "nested more than " + std::to_string(deep->depth()) + " levels deep, more than a config may be";
  return e.msg;
}

std::string shortestNumber(double value)
{
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

std::optional<std::string> outsideRange(const std::string& name, double value, const Range& range)
{
  if (range.contains(value))
    return std::nullopt;
  if (std::isnan(value))
    return name + ": NaN is not allowed (allowed range " + range.describe() + ")";
  return name + ": " + shortestNumber(value) + " is outside the allowed range " + range.describe();
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
  : node_(node), file_(std::move(file)), path_(std::move(path))
{
  if (!node_.IsMap())
    throw ConfigError(file_, path_.empty() ? std::string("(top level)") : path_,
                      "expected a mapping of keys, found " + describeNode(node_));
}

namespace
{
thread_local KeyReadLog* t_key_read_log = nullptr;
}

KeyReadLog::KeyReadLog() : previous_(t_key_read_log)
{
  t_key_read_log = this;
}

KeyReadLog::~KeyReadLog()
{
  t_key_read_log = previous_;
}

KeyReadLog* KeyReadLog::current()
{
  return t_key_read_log;
}

void YamlMap::logRead(KeyRead::Kind kind, const std::string& key, bool required, const Range& range, long lo, long hi,
                      const std::vector<std::string>& allowed) const
{
  if (KeyReadLog* log = t_key_read_log)
  {
    KeyRead read;
    read.kind = kind;
    read.path = keyPath(key);
    read.required = required;
    read.range = range;
    read.lo = lo;
    read.hi = hi;
    read.allowed = allowed;
    log->add(std::move(read));
  }
}

std::string YamlMap::keyPath(const std::string& key) const
{
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& what) const
{
  throw ConfigError(file_, keyPath(key), what);
}

bool YamlMap::has(const std::string& key) const
{
  return static_cast<bool>(node_[key]);
}

void YamlMap::accept(const std::string& key) const
{
  read_.insert(key);
}

YAML::Node YamlMap::required(const std::string& key) const
{
  read_.insert(key);
  const YAML::Node n = node_[key];
  if (!n)
    fail(key, "missing required key" + misspellingHint(key));
  return n;
}

std::string YamlMap::misspellingHint(const std::string& key) const
{
  // One typo away and not a key read so far: "radius_max_m" is two edits from "radius_min_m".
  for (const auto& entry : node_)
  {
    const std::string found = entry.first.Scalar();
    if (found != key && !read_.count(found) && typoDistance(found, key) == 1)
      return " (found " + keyPath(found) + ": a misspelling of " + key + "?)";
  }
  return "";
}

double YamlMap::toNumber(const std::string& key, const YAML::Node& n) const
{
  if (!n.IsScalar())
    fail(key, "expected a number, found " + describeNode(n));
  double v = 0.0;
  if (!YAML::convert<double>::decode(n, v))
    fail(key, "expected a number, found " + describeNode(n));
  if (std::isnan(v))
    fail(key, "NaN is not allowed");
  return v;
}

double YamlMap::number(const std::string& key, const Range& range) const
{
  return readNumber(key, range, nullptr);
}

double YamlMap::readNumber(const std::string& key, const Range& range, const double* fallback) const
{
  logRead(KeyRead::Kind::Number, key, fallback == nullptr, range);
  if (fallback && !has(key))
  {
    read_.insert(key);
    return *fallback;
  }
  if (!has(key))
  {
    read_.insert(key);
    fail(key, "missing required key" + misspellingHint(key) + ": a number in the allowed range " + range.describe());
  }
  const YAML::Node n = required(key);
  const double v = toNumber(key, n);
  if (!range.contains(v))  // quoted as the user wrote it: 100.0001 is not "100", 5e-324 not 4.94066e-324
    fail(key, n.Scalar() + " is outside the allowed range " + range.describe());
  return v;
}

double YamlMap::number(const std::string& key, const Range& range, double fallback) const
{
  return readNumber(key, range, &fallback);
}

long YamlMap::integer(const std::string& key, long lo, long hi) const
{
  return readInteger(key, lo, hi, nullptr);
}

long YamlMap::readInteger(const std::string& key, long lo, long hi, const long* fallback) const
{
  logRead(KeyRead::Kind::Integer, key, fallback == nullptr, Range::any(), lo, hi);
  if (fallback && !has(key))
  {
    read_.insert(key);
    return *fallback;
  }
  if (!has(key))
  {
    read_.insert(key);
    fail(key, "missing required key" + misspellingHint(key) + ": an integer in the allowed range [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  const YAML::Node n = required(key);
  long v = 0;
  if (!n.IsScalar() || !YAML::convert<long>::decode(n, v))
    fail(key, "expected an integer, found " + describeNode(n));
  if (v < lo || v > hi)
    fail(key, std::to_string(v) + " is outside the allowed range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "]");
  return v;
}

long YamlMap::integer(const std::string& key, long lo, long hi, long fallback) const
{
  return readInteger(key, lo, hi, &fallback);
}

bool YamlMap::boolean(const std::string& key, bool fallback) const
{
  logRead(KeyRead::Kind::Boolean, key, false);
  read_.insert(key);
  if (!has(key))
    return fallback;
  const YAML::Node n = node_[key];
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
    fail(key, "expected true or false, found " + describeNode(n));
  return v;
}

std::string YamlMap::text(const std::string& key, const std::string& fallback) const
{
  logRead(KeyRead::Kind::Text, key, false);
  read_.insert(key);
  if (!has(key))
    return fallback;
  const YAML::Node n = node_[key];
  if (!n.IsScalar())
    fail(key, "expected a string, found " + describeNode(n));
  return n.Scalar();
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& allowed,
                            const std::string& fallback) const
{
  logRead(KeyRead::Kind::Choice, key, false, Range::any(), 0, 0, allowed);
  read_.insert(key);
  if (!has(key))
    return fallback;
  const YAML::Node n = node_[key];
  std::string list;
  for (const std::string& a : allowed)
    list += (list.empty() ? "" : " | ") + a;
  if (!n.IsScalar() || std::find(allowed.begin(), allowed.end(), n.Scalar()) == allowed.end())
    fail(key, describeNode(n) + " is not one of " + list);
  return n.Scalar();
}

Vec3 YamlMap::vector3(const std::string& key, const Range& component_range) const
{
  return readVector3(key, component_range, nullptr);
}

Vec3 YamlMap::readVector3(const std::string& key, const Range& component_range, const Vec3* fallback) const
{
  logRead(KeyRead::Kind::Vector3, key, fallback == nullptr, component_range);
  if (fallback && !has(key))
  {
    read_.insert(key);
    return *fallback;
  }
  const YAML::Node n = required(key);
  if (!n.IsSequence() || n.size() != 3)
    fail(key, "expected a list of three numbers [x, y, z], found " + describeNode(n));
  Vec3 v;
  for (int d = 0; d < 3; ++d)
  {
    v[d] = toNumber(key, n[d]);
    if (!component_range.contains(v[d]))
      fail(key, "component " + n[d].Scalar() + " is outside the allowed range " + component_range.describe());
  }
  return v;
}

Vec3 YamlMap::vector3(const std::string& key, const Range& component_range, const Vec3& fallback) const
{
  return readVector3(key, component_range, &fallback);
}

Vec3 YamlMap::direction(const std::string& key, const Vec3& fallback) const
{
  const Vec3 v = vector3(key, Range::any(), fallback);
  if (!(v.norm() > 0.0))
    fail(key, "a direction must be a non-zero vector");
  return v.normalized();
}

YamlMap YamlMap::map(const std::string& key) const
{
  // Whether a section may be left out is its reader's (has() first, or not): logged as optional,
  // its keys' own reads say which of them are required.
  logRead(KeyRead::Kind::Map, key, false);
  return YamlMap(required(key), file_, keyPath(key));
}

std::vector<YAML::Node> YamlMap::sequence(const std::string& key) const
{
  logRead(KeyRead::Kind::Sequence, key, false);
  read_.insert(key);
  std::vector<YAML::Node> out;
  if (!has(key))
    return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence())
    fail(key, "expected a list, found " + describeNode(n));
  for (const YAML::Node& element : n)
    out.push_back(element);
  return out;
}

void YamlMap::finish() const
{
  for (const auto& entry : node_)
  {
    const std::string key = entry.first.Scalar();
    if (read_.count(key))
      continue;
    std::string best;
    std::size_t best_distance = 4;
    for (const std::string& known : read_)
    {
      const std::size_t d = editDistance(key, known);
      if (d < best_distance)
      {
        best_distance = d;
        best = known;
      }
    }
    std::string allowed;
    for (const std::string& known : read_)
      allowed += (allowed.empty() ? "" : ", ") + known;
    fail(key, "unknown key" + (best.empty() ? std::string() : " (did you mean '" + best + "'?)") +
                  "; allowed here: " + allowed);
  }
}

std::string yamlText(const YAML::Node& node)
{
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string quotedOverride(const std::string& key, const std::string& text)
{
  YAML::Emitter out;
  out << YAML::DoubleQuoted << text;
  return key + "=" + out.c_str();
}

void applyOverrides(YAML::Node& root, const std::vector<std::string>& overrides, const std::string& file)
{
  for (const std::string& item : overrides)
  {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(file, item, "an override must look like key.path=value");
    const std::string path = item.substr(0, eq);
    // "a..b", ".a" or "a." name no key at the empty place ("a." used to set a).
    if (path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
      throw ConfigError(file, path, "an empty key in the dotted path; an override must look like key.path=value");
    YAML::Node value;
    try
    {
      value = YAML::Load(item.substr(eq + 1));
    }
    catch (const YAML::Exception& e)
    {
      throw ConfigError(file, path, "cannot parse the override value: " + yamlParseError(e));
    }
    checkKeys(value, file, path);
    std::vector<std::string> keys;
    std::stringstream ss(path);
    for (std::string k; std::getline(ss, k, '.');)
      keys.push_back(k);
    // Walk with explicit node copies: yaml-cpp nodes are handles, so assignments land in root.
    std::vector<YAML::Node> chain{ root };
    for (std::size_t d = 0; d + 1 < keys.size(); ++d)
    {
      YAML::Node parent = chain.back();
      const std::string& k = keys[d];
      if (parent.IsSequence())
      {
        const std::optional<std::size_t> index = parseIndex(k);
        if (!index || *index >= parent.size())
          throw ConfigError(file, path, "'" + k + "' is not an index of the list (size " +
                                            std::to_string(parent.size()) + ")");
        chain.push_back(parent[*index]);
      }
      else if (parent.IsScalar())
      {
        throw ConfigError(file, path, (d == 0 ? std::string("the top level") : "'" + keys[d - 1] + "'") +
                                          " holds a value, not a mapping of keys");
      }
      else
      {
        if (!parent[k])
          parent[k] = YAML::Node(YAML::NodeType::Map);
        chain.push_back(parent[k]);
      }
    }
    YAML::Node parent = chain.back();
    if (parent.IsScalar())
      throw ConfigError(file, path,
                        (keys.size() < 2 ? std::string("the top level") : "'" + keys[keys.size() - 2] + "'") +
                            " holds a value, not a mapping of keys");
    if (parent.IsSequence())
    {
      const std::string& k = keys.back();
      const std::optional<std::size_t> index = parseIndex(k);
      if (!index || *index >= parent.size())
        throw ConfigError(file, path, "'" + k + "' is not an index of the list (size " +
                                          std::to_string(parent.size()) + ")");
      parent[*index] = value;
    }
    else
    {
      parent[keys.back()] = value;
    }
  }
}

YAML::Node loadYamlFile(const std::string& file)
{
  if (const std::string why = whyNotReadable(file, file_bounds::kConfig); !why.empty())
    throw ConfigError(file, "", why == "no such file" ? "cannot open the file: no such file" : why);
  std::string text;
  try
  {
    text = readRegularFile(file, file_bounds::kConfig);
  }
  catch (const FileReadError& e)
  {
    throw ConfigError(file, "", std::string("cannot read the file (") + e.what() + ")");
  }
  YAML::Node root;
  try
  {
    root = YAML::Load(text);
  }
  catch (const YAML::Exception& e)
  {
    throw ConfigError(file, "", "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " +
                                    yamlParseError(e));
  }
  catch (const std::exception& e)  // a read error of the stream (a device, a vanished file)
  {
    throw ConfigError(file, "", std::string("cannot read the file: ") + e.what());
  }
  checkKeys(root, file, "");
  return root;
}
}  // namespace ice_ridge_dem
