#pragma once
// ROS parameters of MappingNodelet -> the library's Configs. Parameter names are the Config field
// names (e.g. ~resolution, ~inflation_radius, ~skip_pixel); config/mapping.yaml lists them all.

#include <string>

#include "active_hpe/mapping/depth_projector.h"
#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/ros/param_reader.h"

namespace active_hpe::mapping {

struct MappingNodeConfig {
  OccupancyGridConfig grid;
  DepthProjectorConfig projector;
  EsdfConfig esdf;
  std::string world_frame = "world";
  std::string map_name = "local_map";        // MapRegistry name the planner reads
  double visualization_rate = 2.0;           // Hz of sim time for the rviz clouds
  double esdf_slice_height = 1.0;            // m (world z) of the published ESDF slice
  std::string prior_map;                     // .bt loaded into the window as it moves; empty: none
  std::string save_map_path = "active_hpe_map.bt";  // where ~save_map writes (relative: ROS_HOME / cwd)
  bool frame_ack = false;                    // acknowledge every depth frame on /sim/frame_ack (lockstep)
};

// Reads (through `params`, which records every key read: the nodelet then refuses any other key with
// ParamReader::refuseUnknown) and validates every parameter; throws std::invalid_argument naming the
// bad one.
MappingNodeConfig readMappingParameters(ParamReader& params);

}  // namespace active_hpe::mapping
