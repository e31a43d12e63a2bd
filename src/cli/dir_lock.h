#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace ice_ridge_dem
{
/// An exclusive flock on a file, released when this goes out of scope (or the process ends,
/// however it ends: the kernel drops it).
class FileLock
{
public:
  /// Waits for the lock.
  explicit FileLock(const std::string& path);
  /// The lock if no one holds it, else nothing (without waiting).
  static std::unique_ptr<FileLock> tryLock(const std::string& path);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  int fd() const { return fd_; }

private:
  explicit FileLock(int locked_fd) : fd_(locked_fd) {}
  int fd_;
};

/// A directory another ridge_dem is writing: the message names it and the holder's pid.
class DirectoryInUse : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// One writer at a time in an output directory: DIR/.ridge_dem.lock, locked for as long as this
/// lives, with the holder's pid and command written in it. Throws DirectoryInUse ("DIR is in use
/// by another ridge_dem (pid N: ridge_dem punch ...)") when another process holds it.
class DirectoryLock
{
public:
  DirectoryLock(const std::string& dir, const std::string& command);

private:
  std::unique_ptr<FileLock> lock_;
};
}  // namespace ice_ridge_dem
