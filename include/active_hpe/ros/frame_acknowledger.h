#pragma once
// A nodelet's part in the simulator's lockstep (config/sim.yaml clock/acknowledgers; the protocol is
// active_hpe/ros/frame_ack.py's): acknowledgements on /sim/frame_ack (std_msgs/Header stamped with
// the frame's time, frame_id = the node's name), and "ready" (stamped 0), said again and again on a
// wall timer while sim time stands at 0, once the node's own condition holds.

#include <ros/ros.h>
#include <std_msgs/Header.h>

#include <functional>
#include <string>
#include <utility>

namespace active_hpe {

class FrameAcknowledger {
 public:
  // nh: whose callback queue runs the ready timer; name: the node's name; ready: true once the node
  // can handle a frame (e.g. its inputs are connected).
  FrameAcknowledger(ros::NodeHandle nh, std::string name, std::function<bool()> ready)
      : name_(std::move(name)), ready_(std::move(ready)) {
    publisher_ = nh.advertise<std_msgs::Header>("/sim/frame_ack", 10);
    // Wall time: sim time does not move until every acknowledger is ready.
    ready_timer_ = nh.createWallTimer(ros::WallDuration(0.25), [this](const ros::WallTimerEvent&) {
      if (ros::Time::now().isZero() && ready_()) acknowledge(ros::Time(0));
    });
  }

  // This node is done with the frame stamped `stamp`.
  void acknowledge(const ros::Time& stamp) {
    std_msgs::Header ack;
    ack.stamp = stamp;
    ack.frame_id = name_;
    publisher_.publish(ack);
  }

 private:
  std::string name_;
  std::function<bool()> ready_;
  ros::Publisher publisher_;
  ros::WallTimer ready_timer_;
};

}  // namespace active_hpe
