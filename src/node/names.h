#pragma once

/// The names of the node's topics, services, action and tf frames, in one place (docs/node.md
/// lists them). Topics and services are private (under the
/// node's name, /ridge_sim/...), but for /clock, /tf and /diagnostics.
namespace ice_ridge_dem::node::names
{
// Topics.
constexpr const char* kIndenterForce = "indenter/force";    ///< IndenterForce: the punch's load
constexpr const char* kIndenterWrench = "indenter/wrench";  ///< WrenchStamped: the blocks' load on the indenter
constexpr const char* kStructureLoad = "structure/load";    ///< IndenterForce: the structure's load
constexpr const char* kStructureForce = "structure/force";  ///< WrenchStamped: the structure's load on the keel
constexpr const char* kBondState = "bonds/state";
constexpr const char* kMarkers = "markers";
constexpr const char* kSectionMarkers = "section/markers";
constexpr const char* kStatus = "status";
constexpr const char* kRunInfo = "run_info";
constexpr const char* kDriveCommand = "drive/command";  ///< std_msgs/Float64 in: m/s along the drive axis
constexpr const char* kClock = "/clock";

// Services and the action.
constexpr const char* kSetBondParams = "set_bond_params";
constexpr const char* kGetBondParams = "get_bond_params";
constexpr const char* kStartPunch = "start_punch";
constexpr const char* kStopPunch = "stop_punch";
constexpr const char* kReset = "reset";
constexpr const char* kPause = "pause";
constexpr const char* kSaveCheckpoint = "save_checkpoint";
constexpr const char* kStep = "step";
constexpr const char* kGetPhysicsProperties = "get_physics_properties";
constexpr const char* kPunchAction = "punch";

// tf frames (each after ~frame_prefix).
constexpr const char* kWorldFrame = "world";
constexpr const char* kIndenterFrame = "indenter";
constexpr const char* kStructureFrame = "structure";
constexpr const char* kSectionFrame = "section";
}  // namespace ice_ridge_dem::node::names
