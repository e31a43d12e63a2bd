#include "bag_recorder.h"

#include <ctime>

#include <ros/console.h>
#include <unistd.h>

namespace ice_ridge_dem::node
{
std::string BagRecorder::open(const std::string& path)
{
  close();
  std::lock_guard<std::mutex> lock(mutex_);
  try
  {
    auto bag = std::make_unique<rosbag::Bag>();
    bag->setChunkThreshold(kChunkBytes);
    bag->open(path, rosbag::bagmode::Write);
    bag_ = std::move(bag);
    path_ = path;
    return "";
  }
  catch (const rosbag::BagException& e)
  {
    return e.what();
  }
}

void BagRecorder::close()
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bag_)
    return;
  try
  {
    bag_->close();
  }
  catch (const rosbag::BagException& e)
  {
    ROS_ERROR("ridge_sim: closing the bag %s: %s", path_.c_str(), e.what());
  }
  bag_.reset();
}

bool BagRecorder::isOpen() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return bag_ != nullptr;
}

std::string BagRecorder::path() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return path_;
}

void BagRecorder::failed(const std::string& what)
{
  ROS_ERROR("ridge_sim: writing the bag %s failed (%s); recording stops, the run goes on", path_.c_str(),
            what.c_str());
  try
  {
    bag_->close();
  }
  catch (const rosbag::BagException&)
  {
  }
  bag_.reset();
}

std::string bagPath(const std::string& dir, const std::string& session, uint32_t run_id)
{
  return dir + "/ridge_sim_" + session + "_run" + std::to_string(run_id) + ".bag";
}

std::string newSession()
{
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  return std::string(stamp) + "-" + std::to_string(static_cast<long>(getpid()));
}
}  // namespace ice_ridge_dem::node
