// rostest: in lockstep, sim time stops at every camera frame (15 Hz of sim time) until the frame is
// acknowledged, however long the pipeline takes, and tf already reaches the frame's time while held.
// This node plays the camera and the perception pipeline (the one acknowledger, which time 0 waits
// for too); meanwhile a commanded hover holds.

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>

#include "active_hpe/PositionCommand.h"

namespace {

constexpr double kFramePeriod = 1.0 / 15.0;  // clock/camera_rate of config/sim.yaml
constexpr double kStep = 0.002;              // clock/step

struct Recorder {
  double clock = 0.0;
  nav_msgs::Odometry last_odom;
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg) { clock = msg->clock.toSec(); }
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg) { last_odom = *msg; }
};

}  // namespace

TEST(SimLockstep, SimTimeHoldsAtEveryFrameUntilAcknowledged) {
  ros::NodeHandle nh;
  Recorder recorder;
  ros::Subscriber clock_sub = nh.subscribe("/clock", 100, &Recorder::onClock, &recorder);
  ros::Subscriber odom_sub = nh.subscribe("sim/odom", 100, &Recorder::onOdom, &recorder);
  ros::Publisher ack_pub = nh.advertise<std_msgs::Header>("sim/frame_ack", 10);
  ros::Publisher command_pub = nh.advertise<active_hpe::PositionCommand>("sim/position_cmd", 1, /*latch=*/true);
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  // Time 0 is held until this node, the one acknowledger, says it is ready.
  std_msgs::Header ready;
  ready.frame_id = ros::this_node::getName();
  const ros::WallTime start_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::Time::now().isZero()) {
    ASSERT_LT(ros::WallTime::now(), start_deadline) << "sim time never started";
    ack_pub.publish(ready);
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }

  active_hpe::PositionCommand command;
  command.header.frame_id = "world";
  command.position.x = 3.0;
  command.position.z = 1.8;
  command.yaw = M_PI;
  command.gimbal_pitch = std::nan("");
  command.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_READY;
  command_pub.publish(command);

  auto spinFor = [](double wall_seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
    while (ros::WallTime::now() < end) {
      ros::spinOnce();
      ros::WallDuration(0.001).sleep();
    }
  };
  auto checkHeldFrame = [&](int k, double frame_time) {
    // Held at the first step at or after the frame's time...
    ASSERT_LT(recorder.clock, frame_time + kStep + 1e-6) << "sim time ran past frame " << k;
    // ...with tf there for the frame (a camera renders from it); /tf and /clock are separate
    // connections, so the transform may arrive just after the clock.
    const ros::WallTime tf_deadline = ros::WallTime::now() + ros::WallDuration(5.0);
    while (!tf_buffer.canTransform("world", "camera", ros::Time(frame_time), ros::Duration(0)) &&
           ros::WallTime::now() < tf_deadline) {
      ros::spinOnce();
      ros::WallDuration(0.0005).sleep();
    }
    ASSERT_TRUE(tf_buffer.canTransform("world", "camera", ros::Time(frame_time), ros::Duration(0))) << k;
    // ...and it stays held while the pipeline works, however slow.
    spinFor(0.03);
    ASSERT_LT(recorder.clock, frame_time + kStep + 1e-6) << "sim time did not wait for frame " << k;
  };
  ros::spinOnce();
  // The frame sim time is held at now (the clock has reached it, not the next one).
  const int first = std::max(1, static_cast<int>(std::floor(recorder.clock / kFramePeriod + 1e-6)));
  constexpr int kFrames = 60;  // 4 s of sim time
  for (int k = first; k < first + kFrames; ++k) {
    const double frame_time = k * kFramePeriod;
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while (recorder.clock < frame_time - 1e-6) {
      ASSERT_LT(ros::WallTime::now(), deadline) << "sim time stalled before frame " << k;
      ros::spinOnce();
      ros::WallDuration(0.0005).sleep();
    }
    // The frame held when this node joined was the one whose tf it could not hear: just release it.
    if (k > first) {
      checkHeldFrame(k, frame_time);
      if (HasFatalFailure()) return;
    }
    std_msgs::Header ack;
    ack.frame_id = ros::this_node::getName();
    ack.stamp = ros::Time(frame_time);
    ack_pub.publish(ack);
  }
  const auto& p = recorder.last_odom.pose.pose.position;
  EXPECT_LT(std::hypot(p.x - 3.0, p.y, p.z - 1.8), 0.05) << "hover at (3, 0, 1.8) not reached or not held";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_lockstep");
  return RUN_ALL_TESTS();
}
