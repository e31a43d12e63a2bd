#pragma once

#include <cstdint>
#include <string>

namespace ice_ridge_dem
{
/// Format version of checkpoint files. Raise it whenever what a checkpoint holds changes (a
/// column of a table changes its meaning, a value is added to a state); a column added to a
/// table's list is refused by the column counts even without it.
constexpr std::uint32_t kCheckpointFormatVersion = 8;

/// 64-bit FNV-1a hash of `size` bytes: the checkpoint's check against corruption (not against
/// tampering) and the fingerprint of its config.
std::uint64_t fnv1a64(const char* data, std::size_t size);
inline std::uint64_t fnv1a64(const std::string& bytes)
{
  return fnv1a64(bytes.data(), bytes.size());
}

/// Writes a checkpoint file atomically: the header (the magic "RIDGECKP", the format version, a
/// byte-order mark, the payload's size and hash) and the payload go to `path` + ".partial", which
/// is flushed to disk (fsync) and renamed over `path`; the directory is then synced too. A crash
/// at any moment leaves the previous checkpoint or the new one, whole. Throws std::runtime_error
/// naming the file when a write fails.
void writeCheckpointFile(const std::string& path, const std::string& payload);

/// Reads a checkpoint file and returns its payload, checked: throws StateError with the reason
/// (it cannot be read, is not a checkpoint, has another format version or byte order, is
/// truncated, or its hash does not match: corrupt).
std::string readCheckpointFile(const std::string& path);
}  // namespace ice_ridge_dem
