#pragma once
// rviz views of the perception-aware planner: the hemisphere field as arrows around the subject
// (green = good view, red = poor, scaled between the field's best and worst cell so the contrast
// shows whatever the absolute errors), the chosen viewpoint as a large green arrow, the second best
// in yellow, and a horizontal slice of the P-ESDF as a point cloud.

#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "active_hpe/planning/perception_field.h"
#include "active_hpe/planning/pesdf.h"
#include "active_hpe/planning/viewpoint_selector.h"

namespace active_hpe::planning {

visualization_msgs::MarkerArray perceptionFieldMarkers(const PerceptionField& field, const ViewpointDecision* decision,
                                                       double radius, const std::string& frame_id,
                                                       const ros::Time& stamp);

// Cell centres of the P-ESDF in the layer nearest to the height of `centre`, intensity = Xi, leaving
// out the cells closer than `hole_radius` (horizontally) to it: the subject stays visible from above.
sensor_msgs::PointCloud2 pesdfSlice(const PEsdf& pesdf, const Eigen::Vector3d& centre, double hole_radius,
                                    const std::string& frame_id, const ros::Time& stamp);

}  // namespace active_hpe::planning
