#pragma once
// ROS parameters -> the control module's Configs. A parameter that makes no sense stops the
// nodelet at start with a message naming it.

#include <ros/node_handle.h>

#include "active_hpe/control/trajectory_server.h"
#include "active_hpe/ros/param_reader.h"

namespace active_hpe::control {

inline TrajectoryServerConfig trajectoryServerConfigFromRos(const ros::NodeHandle& nh) {
  TrajectoryServerConfig config;
  const ParamReader p(nh);
  p.read("heartbeat_timeout", config.heartbeat_timeout);
  p.read("max_yaw_rate", config.max_yaw_rate);
  p.read("command_rate", config.command_rate);
  config.validate();  // throws std::invalid_argument naming the field (= the parameter)
  return config;
}

}  // namespace active_hpe::control
