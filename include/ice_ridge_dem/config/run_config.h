#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/structure_config.h"
#include "ice_ridge_dem/engine/driven_run.h"

namespace ice_ridge_dem
{
/// The two scenarios a driven run is made for.
enum class Scenario
{
  Punch,      ///< the punch-through test (a punch config)
  Structure,  ///< the keel against a structure (a config with a `structure` section)
};
const char* scenarioName(Scenario scenario);  ///< "punch", "structure"

/// The names of a run's velocity and travel in a request, for messages (start_punch and the
/// ~punch goal by default; dynamic_reconfigure uses its own).
struct MotionNames
{
  const char* velocity = "velocity_mps";
  const char* travel = "final_displacement_m";
};

/// The config of a driven run of either scenario: which one, and its config. What differs
/// between the two is answered here (by a switch over the two), so that the CLI's run, resume
/// and checkpoints and the node hold one run type and never ask which scenario it is.
class RunConfig
{
public:
  RunConfig() = default;  ///< a default punch config
  explicit RunConfig(PunchConfig punch);
  explicit RunConfig(StructureConfig structure);

  Scenario scenario() const;
  const char* name() const { return scenarioName(scenario()); }
  /// The config as its scenario reads it (nullptr for the other).
  const PunchConfig* punch() const { return std::get_if<PunchConfig>(&config_); }
  const StructureConfig* structure() const { return std::get_if<StructureConfig>(&config_); }

  /// The keel's spec: material, water, keel and layer, packing, bonds, step settings and drive
  /// (a structure's keel spec; its indenter fields unused).
  const PunchSpec& keel() const;
  PunchSpec& keel();
  const std::string& packingFile() const;
  long maxBlocks() const;
  const std::string& commandFile() const;

  /// The driven body's schedule: its velocity along the axis and its travel (the punch's
  /// run.indenter_velocity_mps and final_displacement_m; the structure's velocity_mps and travel_m).
  double velocityMps() const;
  double travelM() const;
  /// Why `velocity_mps` and `travel_m` cannot be this run's (the one line names the field as
  /// `names` says, and the config's range), or nothing.
  std::optional<std::string> checkMotion(double velocity_mps, double travel_m, const MotionNames& names = {}) const;
  /// Sets the velocity and travel (checked with checkMotion first). A structure's steady part
  /// then starts at the config's structure.steady_from_m, or at the travel's end when that lies
  /// beyond it (the mean of the last sample): every run measures from the config's own start.
  void setMotion(double velocity_mps, double travel_m);

  /// A run of this config on `keel`, bonds formed.
  DrivenRun makeRun(const Keel& keel) const;
  /// Whether the failure mode of the paper's Figure 3 applies to its history (the punch's).
  bool classifiesFailure() const { return scenario() == Scenario::Punch; }

  /// The fully resolved config in its file's layout.
  YAML::Node toYaml() const;

private:
  std::variant<PunchConfig, StructureConfig> config_;
  double steady_from_given_m_ = 0.0;  ///< a structure's structure.steady_from_m as read
};

/// Whether a YAML tree is a structure config: it has a `structure` section.
bool isStructureConfig(const YAML::Node& root);
/// Reads a punch or a structure config (the latter when it has a `structure` section), with
/// "key.path=value" overrides applied first. Throws ConfigError naming the file, key and range.
RunConfig loadRunFile(const std::string& file, const std::vector<std::string>& overrides = {});
/// The same from YAML text of a known scenario (a checkpoint's copy of the resolved config);
/// `name` stands for the file in messages.
RunConfig loadRunText(const std::string& text, Scenario scenario, const std::string& name);
}  // namespace ice_ridge_dem
