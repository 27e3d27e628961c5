// rostest (mapping_wall.test): feeds MappingNodelet a synthetic depth image of a wall 3 m in front
// of the camera, with tf and /clock, and checks the occupied voxel cloud: every voxel on the wall
// plane, and the visible part of the wall covered. Bad images sent first must not stop the node.

#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <sensor_msgs/image_encodings.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "active_hpe/mapping/octomap_io.h"

namespace {

constexpr int kWidth = 640, kHeight = 480;
// The wall at x = 3.04 m lies inside the cell layer [3.0, 3.1), not on a cell boundary.
constexpr double kFocal = 385.0, kWallDistance = 3.04, kWallCellCentre = 3.05, kCameraHeight = 1.5, kResolution = 0.1;

sensor_msgs::Image depthImage(const ros::Time& stamp, const std::string& encoding, int width, int height,
                              float depth) {
  sensor_msgs::Image image;
  image.header.stamp = stamp;
  image.header.frame_id = "camera";
  image.width = width;
  image.height = height;
  image.encoding = encoding;
  const int bytes = encoding == sensor_msgs::image_encodings::TYPE_32FC1 ? 4 : 1;
  image.step = width * bytes;
  image.data.resize(size_t(image.step) * height);
  if (bytes == 4)
    for (size_t i = 0; i < size_t(width) * height; ++i) std::memcpy(&image.data[4 * i], &depth, 4);
  return image;
}

class WallTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10, true);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/depth/image_raw", 10);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/camera/depth/camera_info", 10, true);
    cloud_sub_ = nh_.subscribe("/mapping/occupied_voxels", 1, &WallTest::cloudCallback, this);

    // Camera at (0, 0, 1.5) looking along world +x: optical x = world -y, optical y = world -z.
    geometry_msgs::TransformStamped camera;
    camera.header.frame_id = "world";
    camera.child_frame_id = "camera";
    camera.transform.translation.z = kCameraHeight;
    camera.transform.rotation.x = -0.5;
    camera.transform.rotation.y = 0.5;
    camera.transform.rotation.z = -0.5;
    camera.transform.rotation.w = 0.5;
    tf_broadcaster_.sendTransform(camera);

    sensor_msgs::CameraInfo info;
    info.header.frame_id = "camera";
    info.width = kWidth;
    info.height = kHeight;
    info.K = {kFocal, 0, 319.5, 0, kFocal, 239.5, 0, 0, 1};
    info_pub_.publish(info);
  }

  void advanceClock(double seconds) {
    now_ += ros::Duration(seconds);
    rosgraph_msgs::Clock clock;
    clock.clock = now_;
    clock_pub_.publish(clock);
  }

  void cloudCallback(const sensor_msgs::PointCloud2ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg->width * msg->height > 0) cloud_ = msg;
  }

  sensor_msgs::PointCloud2ConstPtr latestCloud() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cloud_;
  }

  ros::NodeHandle nh_;
  ros::Publisher clock_pub_, depth_pub_, info_pub_;
  ros::Subscriber cloud_sub_;
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
  ros::Time now_{100.0};
  std::mutex mutex_;
  sensor_msgs::PointCloud2ConstPtr cloud_;
};

TEST_F(WallTest, WallVoxelsAreOnTheWall) {
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // Wait (wall time) until the nodelet listens.
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(20.0);
  while (depth_pub_.getNumSubscribers() == 0 && ros::WallTime::now() < give_up) {
    advanceClock(0.05);
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(depth_pub_.getNumSubscribers(), 0u) << "the mapping nodelet never subscribed";

  // Bad input first: a wrong encoding and a size mismatch, both to be dropped with a warning.
  advanceClock(0.1);
  depth_pub_.publish(depthImage(now_, sensor_msgs::image_encodings::MONO8, kWidth, kHeight, 0.0f));
  depth_pub_.publish(depthImage(now_, sensor_msgs::image_encodings::TYPE_32FC1, 320, 240, float(kWallDistance)));

  sensor_msgs::PointCloud2ConstPtr cloud;
  while (!cloud && ros::WallTime::now() < give_up) {
    advanceClock(0.1);
    depth_pub_.publish(depthImage(now_, sensor_msgs::image_encodings::TYPE_32FC1, kWidth, kHeight, float(kWallDistance)));
    ros::WallDuration(0.1).sleep();
    cloud = latestCloud();
  }
  ASSERT_TRUE(cloud) << "no occupied voxels published";

  // The visible wall: y within +-3 * 319.5 / 385 m, z within 1.5 +- 3 * 239.5 / 385 m, one cell
  // thick at x = 3 m. Every voxel must lie on it; nearly all of its cells must be there.
  const double half_width = kWallDistance * 319.5 / kFocal, half_height = kWallDistance * 239.5 / kFocal;
  const double expected_cells = (2 * half_width / kResolution) * (2 * half_height / kResolution);
  size_t count = 0;
  for (sensor_msgs::PointCloud2ConstIterator<float> x(*cloud, "x"), y(*cloud, "y"), z(*cloud, "z"); x != x.end();
       ++x, ++y, ++z, ++count) {
    ASSERT_NEAR(*x, kWallCellCentre, 1e-3) << "voxel off the wall at " << *x << " " << *y << " " << *z;
    ASSERT_LE(std::abs(*y), half_width + kResolution);
    ASSERT_LE(std::abs(*z - kCameraHeight), half_height + kResolution);
  }
  EXPECT_GT(count, 0.9 * expected_cells);
  EXPECT_LT(count, 1.2 * expected_cells);

  // ~save_map writes the map; the wall is in it, the free space in front of it too.
  std::string path;
  ASSERT_TRUE(nh_.getParam("/mapping/save_map_path", path));
  std_srvs::Trigger save;
  ASSERT_TRUE(ros::service::waitForService("/mapping/save_map", ros::Duration(5.0)));
  ASSERT_TRUE(ros::service::call("/mapping/save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  const auto tree = active_hpe::mapping::readOctomap(path);
  std::remove(path.c_str());
  const auto* wall = tree->search(kWallCellCentre, 0.05, kCameraHeight + 0.05);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(tree->isNodeOccupied(wall));
  const auto* in_front = tree->search(1.55, 0.05, kCameraHeight + 0.05);
  ASSERT_NE(in_front, nullptr);
  EXPECT_FALSE(tree->isNodeOccupied(in_front));
  spinner.stop();
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_mapping_wall");
  return RUN_ALL_TESTS();
}
