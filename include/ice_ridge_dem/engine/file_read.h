#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace ice_ridge_dem
{
/// A file the tools refuse to read: missing, not a regular file (a directory, a FIFO, a device
/// such as /dev/zero: each would hang or grow without end), larger than its bound, or unreadable.
/// The message is one line: "PATH: is a directory" and the like.
class FileReadError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The bounds of what the tools read, bytes: each far above any real file of its kind.
namespace file_bounds
{
constexpr std::uintmax_t kConfig = 256ull << 20;      ///< a YAML config or scene (1M particles: 120 MB)
constexpr std::uintmax_t kKeel = 2ull << 30;          ///< a packing file (20M blocks at 100 bytes a row)
constexpr std::uintmax_t kCheckpoint = 16ull << 30;   ///< a checkpoint (about 1 kB a block)
constexpr std::uintmax_t kSmallJson = 64ull << 20;    ///< sweep.json, a run's summary.json
}  // namespace file_bounds

/// The whole contents of `path`, which must be a regular file (after symbolic links) of at most
/// `max_bytes`; checked before it is opened, so that a FIFO or a device is never read. Throws
/// FileReadError naming the path and why.
std::string readRegularFile(const std::string& path, std::uintmax_t max_bytes);
/// Why `path` cannot be read by readRegularFile ("" when it can): the same checks, nothing read.
std::string whyNotReadable(const std::string& path, std::uintmax_t max_bytes);
}  // namespace ice_ridge_dem
