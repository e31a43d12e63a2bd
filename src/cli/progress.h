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
  /// Reports done_fraction and the text detail() returns, when a report is due: a run calls it
  /// every step, and the text (a few formatted numbers, about a microsecond) is formed only then.
  template <typename Detail>
  void update(double done_fraction, Detail&& detail)
  {
    if (due())
      print(done_fraction, detail());
  }
  void finish(const std::string& detail);

private:
  bool due();  ///< whether a report is due now (and if so, the clock of the last one moves on)
  void print(double done_fraction, const std::string& detail);

  std::string label_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};
}  // namespace ice_ridge_dem
