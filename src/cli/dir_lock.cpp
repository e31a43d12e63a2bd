#include "dir_lock.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace ice_ridge_dem
{
FileLock::FileLock(const std::string& path) : fd_(::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644))
{
  if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
    throw std::runtime_error("cannot lock " + path + ": " + std::strerror(errno));
}

std::unique_ptr<FileLock> FileLock::tryLock(const std::string& path)
{
  const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot lock " + path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
  {
    ::close(fd);
    return nullptr;
  }
  return std::unique_ptr<FileLock>(new FileLock(fd));
}

FileLock::~FileLock()
{
  ::close(fd_);
}

DirectoryLock::DirectoryLock(const std::string& dir, const std::string& command)
{
  const std::string path = dir + "/.ridge_dem.lock";
  lock_ = FileLock::tryLock(path);
  if (!lock_)
  {
    std::ifstream in(path);
    std::string holder;
    std::getline(in, holder);
    throw DirectoryInUse(dir + " is in use by another ridge_dem (" + (holder.empty() ? "a process" : holder) +
                         "): one run at a time writes a directory; give another --out, or wait for it");
  }
  // Who holds it, for the next one's message (the lock is the flock, not this text).
  const std::string who = "pid " + std::to_string(static_cast<long>(::getpid())) + ": " + command + "\n";
  if (::ftruncate(lock_->fd(), 0) == 0)
  {
    ::lseek(lock_->fd(), 0, SEEK_SET);
    const ssize_t written = ::write(lock_->fd(), who.data(), who.size());
    (void)written;  // the text is for messages only
  }
}
}  // namespace ice_ridge_dem
