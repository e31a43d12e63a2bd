#include "node_options.h"

#include "run_driver.h"

#include <cctype>
#include <cmath>
#include <limits>

#include <xmlrpcpp/XmlRpcValue.h>

#include "ice_ridge_dem/config/yaml_reader.h"

namespace ice_ridge_dem::node
{
namespace
{
const char* typeName(const XmlRpc::XmlRpcValue& v)
{
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt:
      return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble:
      return "a number";
    case XmlRpc::XmlRpcValue::TypeString:
      return "a string";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a mapping";
    default:
      return "a value of another type";
  }
}

/// Reads parameter `name` into `out` when it is set; throws when it has the wrong type.
class ParamReader
{
public:
  explicit ParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  void read(const std::string& name, std::string& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(name, v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
      wrongType(name, "a string", v);
    out = static_cast<std::string>(v);
  }
  void read(const std::string& name, bool& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(name, v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
      wrongType(name, "true or false", v);
    out = static_cast<bool>(v);
  }
  void read(const std::string& name, double& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(name, v))
      return;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      out = static_cast<int>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
      out = static_cast<double>(v);
    else
      wrongType(name, "a number", v);
  }
  /// A list of strings, or one string of words separated by white space (rosrun's `_name:=` sets
  /// only scalars).
  void read(const std::string& name, std::vector<std::string>& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(name, v))
      return;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString)
    {
      std::istringstream words(static_cast<std::string>(v));
      out.clear();
      for (std::string word; words >> word;)
        out.push_back(word);
      return;
    }
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray)
      wrongType(name, "a list of strings or a string", v);
    out.clear();
    for (int k = 0; k < v.size(); ++k)
    {
      if (v[k].getType() != XmlRpc::XmlRpcValue::TypeString)
        throw OptionError("~" + name + ": expected a list of strings, found " + typeName(v[k]) + " at index " +
                          std::to_string(k));
      out.push_back(static_cast<std::string>(v[k]));
    }
  }
  void read(const std::string& name, long& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(name, v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt)
      wrongType(name, "an integer", v);
    out = static_cast<int>(v);
  }

private:
  bool get(const std::string& name, XmlRpc::XmlRpcValue& v) const { return nh_.hasParam(name) && nh_.getParam(name, v); }
  [[noreturn]] static void wrongType(const std::string& name, const char* expected, const XmlRpc::XmlRpcValue& v)
  {
    throw OptionError("~" + name + ": expected " + expected + ", found " + typeName(v));
  }
  const ros::NodeHandle& nh_;
};

std::string number(double v)
{
  return shortestNumber(v);  // the value as given: 100.0001 is not "100"
}
}  // namespace

std::optional<std::string> checkNodeOptions(const NodeOptions& o)
{
  const auto in = [](double v, double lo, double hi) { return v > lo && v <= hi; };  // (lo, hi], NaN fails
  if (!in(o.marker_rate_hz, 0.0, 100.0))
    return "~marker_rate_hz: " + number(o.marker_rate_hz) + " is outside the allowed range (0, 100]";
  if (!in(o.full_marker_rate_hz, 0.0, 100.0))
    return "~full_marker_rate_hz: " + number(o.full_marker_rate_hz) + " is outside the allowed range (0, 100]";
  if (!in(o.marker_max_bytes_per_s, 0.0, 1e9))
    return "~marker_max_bytes_per_s: " + number(o.marker_max_bytes_per_s) + " is outside the allowed range (0, 1e9]";
  if (!in(o.status_rate_hz, 0.0, 100.0))
    return "~status_rate_hz: " + number(o.status_rate_hz) + " is outside the allowed range (0, 100]";
  if (const auto error = checkRealTimeFactor(o.real_time_factor, "~real_time_factor"))
    return error;
  if (o.seed && (*o.seed < 0 || *o.seed > std::numeric_limits<int>::max()))
    return "~seed: " + std::to_string(*o.seed) + " is outside the allowed range [0, 2147483647] (-1: the config's)";
  for (char c : o.frame_prefix)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'))
      return "~frame_prefix: \"" + o.frame_prefix + "\" may hold only letters, digits, '_' and '/'";
  // tf2 refuses frame ids with a leading '/' (tf's old global names), and "a//world" is no name.
  if (!o.frame_prefix.empty() && o.frame_prefix.front() == '/')
    return "~frame_prefix: \"" + o.frame_prefix + "\" may not start with '/': tf2 frame ids are relative, e.g. \"left/\"";
  if (o.frame_prefix.find("//") != std::string::npos)
    return "~frame_prefix: \"" + o.frame_prefix + "\" may not hold \"//\"";
  if (!(o.section.width_m > 0.0 && o.section.width_m <= 100.0))
    return "~section_width_m: " + number(o.section.width_m) + " is outside the allowed range (0, 100]";
  if (o.overrides.size() > 1000)
    return "~set: " + std::to_string(o.overrides.size()) + " overrides; at most 1000";
  if (o.config_file.empty())
    return "~config: must name a punch config file";
  if (!(o.vtk_interval_s >= 0.0 && o.vtk_interval_s <= 1e6))
    return "~vtk_interval_s: " + number(o.vtk_interval_s) + " is outside the allowed range [0, 1e6] (0: every force sample)";
  if (o.record && o.bag_dir.empty())
    return "~bag_dir: must name a directory when ~record is true";
  return std::nullopt;
}

NodeOptions readNodeOptions(const ros::NodeHandle& nh, const std::string& default_config)
{
  NodeOptions o;
  o.config_file = default_config;
  const ParamReader p(nh);
  p.read("config", o.config_file);
  p.read("autostart", o.autostart);
  p.read("marker_rate_hz", o.marker_rate_hz);
  p.read("full_marker_rate_hz", o.full_marker_rate_hz);
  p.read("marker_max_bytes_per_s", o.marker_max_bytes_per_s);
  p.read("status_rate_hz", o.status_rate_hz);
  p.read("real_time_factor", o.real_time_factor);
  p.read("frame_prefix", o.frame_prefix);
  p.read("publish_clock", o.publish_clock);
  p.read("record", o.record);
  p.read("bag_dir", o.bag_dir);
  p.read("checkpoint", o.checkpoint_file);
  p.read("command_log", o.command_log);
  p.read("vtk_dir", o.vtk_dir);
  p.read("vtk_interval_s", o.vtk_interval_s);
  p.read("set", o.overrides);
  std::string plane = sectionPlaneName(o.section.plane);
  p.read("section_plane", plane);
  if (const auto named = sectionPlaneNamed(plane))
    o.section.plane = *named;
  else
    throw OptionError("~section_plane: \"" + plane + "\" is not one of xz, yz");
  p.read("section_width_m", o.section.width_m);
  long seed = -1;
  p.read("seed", seed);
  if (seed != -1)
    o.seed = seed;
  if (const auto error = checkNodeOptions(o))
    throw OptionError(*error);
  return o;
}
}  // namespace ice_ridge_dem::node
