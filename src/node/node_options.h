#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "section.h"

namespace ice_ridge_dem::node
{
/// Options of the node, read from its private parameters (docs/node.md, "Parameters").
struct NodeOptions
{
  std::string config_file;
  /// ~set: "dotted.key=value" overrides of the config, as ridge_dem's --set, applied in order
  /// before it is read: a list of strings (a launch file's rosparam), or one string of overrides
  /// separated by white space (rosrun's _set:="drive.mode=command drive.command_timeout_s=1").
  std::vector<std::string> overrides;
  std::optional<long> seed;          ///< none: the config's run.seed
  bool autostart = false;
  double marker_rate_hz = 10.0;      ///< at most; markers are sent only when the world changed
  /// The full 3-D view (~markers) at most this often: it is most of the marker bytes (the quick
  /// keel's array is 42 kB, its section's 5 kB), and the section is what is watched live.
  double full_marker_rate_hz = 2.0;
  double marker_max_bytes_per_s = 1.0e6;  ///< lowers the marker rate of large keels to this bandwidth
  double status_rate_hz = 1.0;
  double clock_interval_s = 0.01;    ///< simulation time between /clock messages
  double real_time_factor = 0.0;     ///< 0: as fast as possible; r > 0: at most r s simulated per s of wall time
  std::string frame_prefix;          ///< prefixed to the tf frames "world" and "indenter"
  bool publish_clock = true;         ///< false: another node owns /clock (two simulations side by side)
  bool record = false;               ///< one bag per run of the force, bond, status and run_info topics
  std::string bag_dir = ".";
  /// ~checkpoint: the file ~save_checkpoint writes; a node started with it naming a file that
  /// exists goes on from that checkpoint instead of packing ("": no checkpoints).
  std::string checkpoint_file;
  /// ~command_log: each run's drive commands as they were taken, a command file
  /// (time_s,velocity_mps) that ridge_dem replays step for step ("": none).
  std::string command_log;
  /// ~vtk_dir: each run's ParaView series in VTK_DIR/run<N>/ while serving, as ridge_dem's --vtk
  /// ("": none); ~vtk_interval_s of simulated time between sets (0: every force sample).
  std::string vtk_dir;
  double vtk_interval_s = 0.0;
  double master_check_period_s = 1.0;  ///< wall time between checks that the master still knows the node
  Section section;                   ///< ~section_plane ("xz", "yz") and ~section_width_m (1 m)
};

/// A private parameter of the wrong type or outside its range; the message names it.
class OptionError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Checks the options' values; the one-line reason of the first bad one, or nothing.
std::optional<std::string> checkNodeOptions(const NodeOptions& options);

/// Reads the node's private parameters (a missing one keeps its default) and checks them; throws
/// OptionError naming the first parameter of the wrong type ("~seed: expected an integer, found a
/// list") or value. `default_config` is used when ~config is not set.
NodeOptions readNodeOptions(const ros::NodeHandle& private_nh, const std::string& default_config);
}  // namespace ice_ridge_dem::node
