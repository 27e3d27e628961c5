// rostest: command a hover away from the start, then check on sim time that the drone holds it and
// that /sim/odom, /clock and the tf world -> camera arrive at their rates.

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "active_hpe/PositionCommand.h"

namespace {

struct Recorder {
  std::vector<nav_msgs::Odometry> odometry;
  int clock_messages = 0;
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg) { odometry.push_back(*msg); }
  void onClock(const rosgraph_msgs::Clock::ConstPtr&) { ++clock_messages; }
};

// Spins until sim time reaches `until` (or a wall timeout, which fails the test).
bool spinUntil(const ros::Time& until, double wall_timeout) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_timeout);
  while (ros::ok() && ros::Time::now() < until) {
    if (ros::WallTime::now() > deadline) return false;
    ros::spinOnce();
    ros::WallDuration(0.002).sleep();
  }
  return true;
}

}  // namespace

TEST(SimHover, CommandedHoverHoldsPositionOnSimTime) {
  ros::NodeHandle nh, pnh("~");
  double x = 0.0, y = 0.0, z = 0.0;
  ASSERT_TRUE(pnh.getParam("hover_x", x) && pnh.getParam("hover_y", y) && pnh.getParam("hover_z", z));
  Recorder recorder;
  ros::Subscriber odom_sub = nh.subscribe("sim/odom", 1000, &Recorder::onOdom, &recorder);
  ros::Subscriber clock_sub = nh.subscribe("/clock", 1000, &Recorder::onClock, &recorder);
  ros::Publisher command_pub = nh.advertise<active_hpe::PositionCommand>("sim/position_cmd", 10, /*latch=*/true);
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  ASSERT_TRUE(ros::Time::waitForValid(ros::WallDuration(20.0))) << "no /clock";
  active_hpe::PositionCommand command;
  command.header.frame_id = "world";
  command.position.x = x;
  command.position.y = y;
  command.position.z = z;
  command.yaw = 0.3;
  command.gimbal_pitch = 0.2;
  command.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_HOLD;
  command.header.stamp = ros::Time::now();
  command_pub.publish(command);

  // Let it fly there and settle (the start is ~3 m away), then record 2 s of hover.
  const ros::Time settle_end = ros::Time::now() + ros::Duration(6.0);
  ASSERT_TRUE(spinUntil(settle_end, 60.0)) << "sim time stalled";
  recorder.odometry.clear();
  recorder.clock_messages = 0;
  const ros::Time record_end = settle_end + ros::Duration(2.0);
  ASSERT_TRUE(spinUntil(record_end, 30.0)) << "sim time stalled";

  ASSERT_GT(recorder.odometry.size(), 50u);
  double worst = 0.0;
  for (const auto& odom : recorder.odometry) {
    const auto& p = odom.pose.pose.position;
    worst = std::max(worst, std::hypot(p.x - x, p.y - y, p.z - z));
    EXPECT_EQ(odom.header.frame_id, "world");
    EXPECT_EQ(odom.child_frame_id, "base_link");
  }
  EXPECT_LT(worst, 0.02) << "hover drifted";
  // 100 Hz on sim time over 2 s: the stamps say so whatever the wall rate was.
  const double span = (recorder.odometry.back().header.stamp - recorder.odometry.front().header.stamp).toSec();
  const double rate = (recorder.odometry.size() - 1) / span;
  EXPECT_NEAR(rate, 100.0, 5.0);
  EXPECT_GT(recorder.clock_messages, 20);

  // Without a subject the gimbal pans with the body: the colour camera at the commanded gimbal pitch
  // (0.2 rad down) and the commanded yaw; the body-fixed depth camera level, at the same yaw.
  for (const auto& [frame, pitch] : {std::pair<std::string, double>{"camera", 0.2}, {"depth_camera", 0.0}}) {
    geometry_msgs::TransformStamped camera;
    ASSERT_NO_THROW(camera = tf_buffer.lookupTransform("world", frame, ros::Time(0), ros::Duration(2.0)));
    const auto& q = camera.transform.rotation;
    // Optical z axis in world: the third column of the rotation.
    const double zx = 2.0 * (q.x * q.z + q.w * q.y), zy = 2.0 * (q.y * q.z - q.w * q.x),
                 zz = 1.0 - 2.0 * (q.x * q.x + q.y * q.y);
    EXPECT_NEAR(std::asin(-zz), pitch, 0.01) << frame;
    EXPECT_NEAR(std::atan2(zy, zx), 0.3, 0.01) << frame;
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_hover");
  return RUN_ALL_TESTS();
}
