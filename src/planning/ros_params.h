#pragma once
// ROS parameters -> the planning module's Configs (one place, the voxblox way). Every key is
// optional and keeps the Config's default; a value that makes no sense throws std::invalid_argument
// naming it, which stops the nodelet at start. The reads here are the nodelet's list of keys: the
// ParamReader records them, and the nodelet then refuses any other key (ParamReader::refuseUnknown).

#include <string>

#include "active_hpe/planning/planner_state_machine.h"
#include "active_hpe/planning/tracking_planner.h"
#include "active_hpe/ros/param_reader.h"

namespace active_hpe::planning {

struct PlannerNodeConfig {
  std::string map_name = "local_map";  // MapRegistry name the mapping nodelet publishes under
  std::string frame_id = "world";
  double replan_rate = 15.0;           // Hz (the paper's)
  double safety_check_rate = 20.0;     // Hz
  double replan_latency = 0.05;        // s: a new trajectory starts this far ahead of now
  double max_tracking_error = 1.0;     // m: farther from the trajectory, replan from odometry
  double visualization_rate = 5.0;     // Hz of markers and P-ESDF slices
  // The simulator's lockstep: instead of at replan_rate, plan every camera frame once its perception
  // field, its map (the acknowledgement of map_node, the mapping nodelet of this manager), the
  // odometry and the subject of its time are in, then acknowledge the frame on /sim/frame_ack.
  bool frame_ack = false;
  std::string map_node = "/mapping";
  void validate() const;
};

TrackingPlannerConfig trackingPlannerConfigFromRos(ParamReader& params);
PlannerStateMachineConfig plannerStateMachineConfigFromRos(ParamReader& params);
PlannerNodeConfig plannerNodeConfigFromRos(ParamReader& params);

}  // namespace active_hpe::planning
