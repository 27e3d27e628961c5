#pragma once
// ROS parameters -> the control module's Configs. A parameter that makes no sense stops the
// nodelet at start with a message naming it. The reads here are the nodelet's list of keys: the
// ParamReader records them, and the nodelet then refuses any other key (ParamReader::refuseUnknown).

#include <string>

#include "active_hpe/control/trajectory_server.h"
#include "active_hpe/ros/param_reader.h"

namespace active_hpe::control {

struct TrajServerNodeConfig {
  TrajectoryServerConfig server;
  std::string frame_id = "world";  // of the position commands
  // false: a command at every 1 / command_rate of sim time; true: one for every ~odom message, stamped
  // with it (the simulator's lockstep awaits it, as PX4's lockstep awaits its controller's output).
  bool command_on_odometry = false;
};

inline TrajServerNodeConfig trajServerNodeConfigFromRos(ParamReader& p) {
  TrajServerNodeConfig config;
  p.read("heartbeat_timeout", config.server.heartbeat_timeout);
  p.read("max_yaw_rate", config.server.max_yaw_rate);
  p.read("command_rate", config.server.command_rate);
  config.server.validate();  // throws std::invalid_argument naming the field (= the parameter)
  p.read("frame_id", config.frame_id);
  p.read("command_on_odometry", config.command_on_odometry);
  return config;
}

}  // namespace active_hpe::control
