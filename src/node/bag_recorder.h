#pragma once

#include <mutex>
#include <string>

#include <ros/time.h>
#include <rosbag/bag.h>

namespace ice_ridge_dem::node
{
/// One bag at a time, written from any thread, that survives a SIGKILL of the node: its chunks
/// are small and sync() closes the open one, so that everything written before the last sync is
/// in complete chunks on disk, which `rosbag reindex` recovers (README, "Bags").
class BagRecorder
{
public:
  /// Chunks are closed when they exceed this size, and at every sync().
  static constexpr uint32_t kChunkBytes = 64 * 1024;

  ~BagRecorder() { close(); }

  /// Opens `path` for writing (closing the open bag first); "" or why it could not.
  std::string open(const std::string& path);
  /// Closes the bag, complete with its index.
  void close();
  bool isOpen() const;
  std::string path() const;

  /// Writes a message; a write error closes the bag with one log line (the run goes on).
  template <typename Message>
  void write(const std::string& topic, const ros::Time& stamp, const Message& message)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    writeLocked(topic, stamp, message, false);
  }

  /// Writes a message and closes the chunk after it: it and all before it are then on disk.
  template <typename Message>
  void writeAndSync(const std::string& topic, const ros::Time& stamp, const Message& message)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    writeLocked(topic, stamp, message, true);
  }

private:
  template <typename Message>
  void writeLocked(const std::string& topic, const ros::Time& stamp, const Message& message, bool sync)
  {
    if (!bag_)
      return;
    try
    {
      // rosbag closes a chunk that exceeds the threshold after a write; 0 closes this one.
      if (sync)
        bag_->setChunkThreshold(0);
      bag_->write(topic, std::max(stamp, ros::TIME_MIN), message);
      if (sync)
        bag_->setChunkThreshold(kChunkBytes);
    }
    catch (const rosbag::BagException& e)
    {
      failed(e.what());
    }
  }
  void failed(const std::string& what);  // mutex_ held

  mutable std::mutex mutex_;
  std::unique_ptr<rosbag::Bag> bag_;
  std::string path_;
};

/// The bag of run `run_id` of a node started at `session` (its wall time, "20260101-120000-<pid>"):
/// DIR/ridge_sim_<session>_run<N>.bag, unique across node starts (run ids restart at 1).
std::string bagPath(const std::string& dir, const std::string& session, uint32_t run_id);
/// The session name of a node started now: local date and time and the process id.
std::string newSession();
}  // namespace ice_ridge_dem::node
