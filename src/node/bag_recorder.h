#pragma once

#include <mutex>
#include <string>

#include <ros/time.h>
#include <boost/make_shared.hpp>
#include <ros/message_traits.h>
#include <ros/this_node.h>
#include <rosbag/bag.h>

namespace ice_ridge_dem::node
{
/// One bag at a time, written from any thread, that survives a SIGKILL of the node: its chunks
/// are small and sync() closes the open one, so that everything written before the last sync is
/// in complete chunks on disk, which `rosbag reindex` recovers (docs/node.md, "Faults").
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

  /// How a topic is recorded: latched topics are played back latched (rosbag play reads the
  /// connection header's `latching`), as rosbag record keeps them.
  enum class Latching
  {
    No,
    Yes,
  };

  /// Writes a message; a write error closes the bag with one log line (the run goes on).
  template <typename Message>
  void write(const std::string& topic, const ros::Time& stamp, const Message& message,
             Latching latching = Latching::No)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    writeLocked(topic, stamp, message, false, latching);
  }

  /// Writes a message and closes the chunk after it: it and all before it are then on disk.
  template <typename Message>
  void writeAndSync(const std::string& topic, const ros::Time& stamp, const Message& message,
                    Latching latching = Latching::No)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    writeLocked(topic, stamp, message, true, latching);
  }

private:
  template <typename Message>
  void writeLocked(const std::string& topic, const ros::Time& stamp, const Message& message, bool sync,
                   Latching latching)
  {
    if (!bag_)
      return;
    try
    {
      // rosbag closes a chunk that exceeds the threshold after a write; 0 closes this one.
      if (sync)
        bag_->setChunkThreshold(0);
      if (latching == Latching::Yes)
        bag_->write(topic, std::max(stamp, ros::TIME_MIN), message, latchedHeader<Message>());
      else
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
  /// The connection header of a latched publisher of this node (rosbag takes a given header as
  /// it is: the type, its md5 sum and definition must be in it).
  template <typename Message>
  static boost::shared_ptr<ros::M_string> latchedHeader()
  {
    auto header = boost::make_shared<ros::M_string>();
    (*header)["type"] = ros::message_traits::datatype<Message>();
    (*header)["md5sum"] = ros::message_traits::md5sum<Message>();
    (*header)["message_definition"] = ros::message_traits::definition<Message>();
    (*header)["callerid"] = ros::this_node::getName();
    (*header)["latching"] = "1";
    return header;
  }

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
