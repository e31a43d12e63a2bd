#include "progress.h"

#include <cstdio>
#include <unistd.h>

namespace ice_ridge_dem
{
Progress::Progress(std::string label)
  : label_(std::move(label))
  , terminal_(isatty(fileno(stderr)) != 0)
  , start_(std::chrono::steady_clock::now())
  , last_(start_)
{
}

bool Progress::due()
{
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < (terminal_ ? 0.2 : 5.0))
    return false;
  last_ = now;
  return true;
}

void Progress::print(double done_fraction, const std::string& detail)
{
  const double elapsed = std::chrono::duration<double>(last_ - start_).count();
  const double eta = done_fraction > 0.0 ? elapsed * (1.0 - done_fraction) / done_fraction : 0.0;
  std::fprintf(stderr, "%s%s %5.1f%%  %s  elapsed %.0f s, eta %.0f s%s", terminal_ ? "\r" : "", label_.c_str(),
               100.0 * done_fraction, detail.c_str(), elapsed, eta, terminal_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void Progress::finish(const std::string& detail)
{
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s done  %s  in %.1f s%s\n", terminal_ ? "\r" : "", label_.c_str(), detail.c_str(), elapsed,
               terminal_ ? "\033[K" : "");
}
}  // namespace ice_ridge_dem
