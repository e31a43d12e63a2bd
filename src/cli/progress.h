#pragma once

#include <chrono>
#include <string>

namespace ice_ridge_dem
{
/// Progress on stderr: a line updated in place on a terminal, otherwise a plain line at most
/// every few seconds (so logs of CI and batch runs stay short).
class Progress
{
public:
  explicit Progress(std::string label);
  void update(double done_fraction, const std::string& detail);
  void finish(const std::string& detail);

private:
  std::string label_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};
}  // namespace ice_ridge_dem
