#include "ice_ridge_dem/engine/file_read.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ice_ridge_dem
{
std::string whyNotReadable(const std::string& path, std::uintmax_t max_bytes)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows symbolic links
  if (ec || !fs::exists(status))
    return "no such file";
  if (fs::is_directory(status))
    return "is a directory, not a file";
  if (!fs::is_regular_file(status))
    return "not a regular file (a FIFO, a socket or a device): refused, it could hang or never end";
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec)
    return "cannot read its size: " + ec.message();
  if (size > max_bytes)
  {
    std::ostringstream what;
    what << "is " << size << " bytes, more than the " << (max_bytes >> 20) << " MiB this kind of file may be";
    return what.str();
  }
  return "";
}

std::string readRegularFile(const std::string& path, std::uintmax_t max_bytes)
{
  if (const std::string why = whyNotReadable(path, max_bytes); !why.empty())
    throw FileReadError(path + ": " + why);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileReadError(path + ": cannot open it: " + std::strerror(errno));
  std::string bytes;
  bytes.resize(static_cast<std::size_t>(std::filesystem::file_size(path)));
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size()))
    bytes.resize(static_cast<std::size_t>(in.gcount()));  // it shrank meanwhile: what is there
  if (in.bad())
    throw FileReadError(path + ": cannot read it");
  return bytes;
}
}  // namespace ice_ridge_dem
