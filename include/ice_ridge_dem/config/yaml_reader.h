#pragma once

#include <initializer_list>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// A configuration error: "FILE: KEY: what is wrong". The CLI prints it and exits 2.
class ConfigError : public std::runtime_error
{
public:
  ConfigError(const std::string& file, const std::string& key, const std::string& what);
};

/// An allowed interval of a number, printed as the user reads it, e.g. "[0, 0.5)".
struct Range
{
  double lo = -1e308;
  double hi = 1e308;
  bool lo_open = false;
  bool hi_open = false;
  bool allow_infinity = false;  ///< +inf accepted (a perfectly rigid wall's modulus)

  static Range closed(double lo, double hi) { return { lo, hi, false, false, false }; }
  static Range positive() { return { 0.0, 1e308, true, false, false }; }
  static Range nonNegative() { return { 0.0, 1e308, false, false, false }; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe() const;
};

/// The shortest text that reads back as exactly `value` (100.0001, 5e-324, 1.3e+08): how a
/// message quotes the number a user gave.
std::string shortestNumber(double value);

/// What went wrong in yaml-cpp's words, or, for a text nested deeper than yaml-cpp reads (its
/// DeepRecursion says only "bad file"), that.
std::string yamlParseError(const YAML::Exception& e);

/// "NAME: VALUE is outside the allowed range RANGE" (or "NAME: NaN is not allowed (allowed range
/// RANGE)") when `value` is outside `range`, else nothing: the one line of a service or a request
/// field checked against a config key's range.
std::optional<std::string> outsideRange(const std::string& name, double value, const Range& range);

/// One key a reader read (KeyReadLog): its dotted path from the file's top, what it must be, and
/// whether the file must hold it.
struct KeyRead
{
  enum class Kind
  {
    Number,
    Integer,
    Boolean,
    Text,
    Choice,
    Vector3,
    Sequence,
    Map,
  } kind = Kind::Number;
  std::string path;
  bool required = false;
  Range range;                       ///< Number; Vector3 (each component)
  long lo = 0, hi = 0;               ///< Integer
  std::vector<std::string> allowed;  ///< Choice
};

/// While one is open on a thread, every YamlMap read on that thread is recorded: the keys of every
/// config kind as their readers read them, for the gate test that tries each with bad values
/// (test_config_gate.cpp), so that a key added to a reader is tried the day it is added.
class KeyReadLog
{
public:
  KeyReadLog();
  ~KeyReadLog();
  KeyReadLog(const KeyReadLog&) = delete;
  KeyReadLog& operator=(const KeyReadLog&) = delete;
  const std::vector<KeyRead>& reads() const { return reads_; }
  /// The log open on this thread, or nullptr.
  static KeyReadLog* current();
  void add(KeyRead read) { reads_.push_back(std::move(read)); }

private:
  std::vector<KeyRead> reads_;
  KeyReadLog* previous_ = nullptr;
};

/// Strict reader of one YAML mapping: every read names its dotted key in errors, and finish()
/// rejects keys nobody read (a misspelt key is an error, never silently ignored).
class YamlMap
{
public:
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;
  std::string keyPath(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  double number(const std::string& key, const Range& range) const;
  double number(const std::string& key, const Range& range, double fallback) const;
  long integer(const std::string& key, long lo, long hi) const;
  long integer(const std::string& key, long lo, long hi, long fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  Vec3 vector3(const std::string& key, const Range& component_range) const;
  Vec3 vector3(const std::string& key, const Range& component_range, const Vec3& fallback) const;
  /// A non-zero vector, returned normalised.
  Vec3 direction(const std::string& key, const Vec3& fallback) const;
  YamlMap map(const std::string& key) const;
  /// Elements of a sequence; an absent key gives an empty list.
  std::vector<YAML::Node> sequence(const std::string& key) const;
  /// Marks a key as known without reading it (for optional sections read elsewhere).
  void accept(const std::string& key) const;
  /// Rejects every key that was not read, suggesting the closest known one.
  void finish() const;
  /// " (found KEY.PATH: a misspelling of KEY?)" when the mapping holds a key one typo away from
  /// `key` that was not read as a key of its own, else "": for the message of a missing key.
  std::string misspellingHint(const std::string& key) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

private:
  YAML::Node required(const std::string& key) const;
  /// The reads with an optional fallback (nullptr: the key is required).
  double readNumber(const std::string& key, const Range& range, const double* fallback) const;
  long readInteger(const std::string& key, long lo, long hi, const long* fallback) const;
  Vec3 readVector3(const std::string& key, const Range& component_range, const Vec3* fallback) const;
  /// Records the read in the thread's KeyReadLog, if one is open.
  void logRead(KeyRead::Kind kind, const std::string& key, bool required, const Range& range = Range::any(),
               long lo = 0, long hi = 0, const std::vector<std::string>& allowed = {}) const;
  double toNumber(const std::string& key, const YAML::Node& node) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> read_;
};

/// Applies "dotted.key=value" overrides (the CLI's --set) to a YAML tree; sequence elements are
/// addressed by index ("particles.0.radius_m"). Throws ConfigError on a malformed override.
void applyOverrides(YAML::Node& root, const std::vector<std::string>& overrides, const std::string& file);

/// "key=VALUE" with VALUE a YAML scalar that reads back as exactly `text` (yaml-cpp quotes it when
/// it must: a path with " #", ": " or a line break), the override every tool builds from a string.
std::string quotedOverride(const std::string& key, const std::string& text);
/// A YAML node as YAML text that reads back as the same node (an override's value).
std::string yamlText(const YAML::Node& node);

/// Loads a YAML file; a missing file or a syntax error is a ConfigError.
YAML::Node loadYamlFile(const std::string& file);
}  // namespace ice_ridge_dem
