#include "ice_ridge_dem/engine/checkpoint_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "ice_ridge_dem/engine/file_read.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
namespace
{
constexpr char kMagic[8] = { 'R', 'I', 'D', 'G', 'E', 'C', 'K', 'P' };
constexpr std::uint32_t kByteOrderMark = 0x01020304;
/// magic, version, byte-order mark, payload size, payload hash
constexpr std::size_t kHeaderBytes = sizeof kMagic + 4 + 4 + 8 + 8;

std::runtime_error writeError(const std::string& path, const char* what)
{
  return std::runtime_error(std::string("cannot ") + what + " " + path + ": " + std::strerror(errno));
}

void writeAll(int fd, const char* data, std::size_t size, const std::string& path)
{
  while (size > 0)
  {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0 && errno == EINTR)
      continue;
    if (written <= 0)
    {
      const int error = written < 0 ? errno : ENOSPC;
      ::close(fd);
      errno = error;
      throw writeError(path, "write");
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

std::string directoryOf(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos)
    return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}
}  // namespace

std::uint64_t fnv1a64(const char* data, std::size_t size)
{
  std::uint64_t hash = 14695981039346656037ull;
  for (std::size_t k = 0; k < size; ++k)
  {
    hash ^= static_cast<unsigned char>(data[k]);
    hash *= 1099511628211ull;
  }
  return hash;
}

void writeCheckpointFile(const std::string& path, const std::string& payload)
{
  StateWriter header;
  header.u32(kCheckpointFormatVersion);
  header.u32(kByteOrderMark);
  header.u64(payload.size());
  header.u64(fnv1a64(payload));
  const std::string partial = path + ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw writeError(partial, "create");
  try
  {
    writeAll(fd, kMagic, sizeof kMagic, partial);
    writeAll(fd, header.bytes().data(), header.bytes().size(), partial);
    writeAll(fd, payload.data(), payload.size(), partial);
    if (::fsync(fd) != 0)
    {
      const int error = errno;
      ::close(fd);
      errno = error;
      throw writeError(partial, "sync");
    }
    if (::close(fd) != 0)
      throw writeError(partial, "close");
    if (std::rename(partial.c_str(), path.c_str()) != 0)
      throw writeError(path, ("rename " + partial + " to").c_str());
  }
  catch (...)
  {
    ::unlink(partial.c_str());  // a failed save leaves the last good checkpoint and nothing else
    throw;
  }
  // The rename itself reaches the disk with the directory.
  const int dir = ::open(directoryOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0)
  {
    ::fsync(dir);
    ::close(dir);
  }
}

std::string readCheckpointFile(const std::string& path)
{
  if (const std::string why = whyNotReadable(path, file_bounds::kCheckpoint); !why.empty())
    throw StateError(why == "no such file" ? "cannot open it: " + why : why);
  std::string bytes;
  try
  {
    bytes = readRegularFile(path, file_bounds::kCheckpoint);
  }
  catch (const FileReadError& e)
  {
    throw StateError(std::string("cannot read it (") + e.what() + ")");
  }
  const std::size_t magic_bytes = std::min(bytes.size(), sizeof kMagic);
  if (bytes.empty() || std::memcmp(bytes.data(), kMagic, magic_bytes) != 0)
    throw StateError(bytes.empty() ? "truncated: the file is empty" : "not a ridge_dem checkpoint (no RIDGECKP header)");
  if (bytes.size() < kHeaderBytes)
    throw StateError("truncated: it ends inside its header");
  StateReader header(bytes.data() + sizeof kMagic, kHeaderBytes - sizeof kMagic);
  const std::uint32_t version = header.u32("the header");
  if (version != kCheckpointFormatVersion)
    throw StateError("checkpoint format version " + std::to_string(version) + ", this ridge_dem reads version " +
                     std::to_string(kCheckpointFormatVersion) + " only");
  if (header.u32("the header") != kByteOrderMark)
    throw StateError("written on a machine of another byte order");
  const std::uint64_t size = header.u64("the header");
  const std::uint64_t hash = header.u64("the header");
  const std::uint64_t have = bytes.size() - kHeaderBytes;
  if (have < size)
  {
    std::ostringstream what;
    what << "truncated: " << have << " of its " << size << " bytes of state";
    throw StateError(what.str());
  }
  if (have > size)
    throw StateError("corrupt: " + std::to_string(have - size) + " bytes beyond its end");
  std::string payload = bytes.substr(kHeaderBytes);
  if (fnv1a64(payload) != hash)
    throw StateError("corrupt: its checksum does not match its contents");
  return payload;
}
}  // namespace ice_ridge_dem
