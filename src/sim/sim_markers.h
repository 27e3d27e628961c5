#pragma once
// rviz markers of the simulator: the world's obstacles and ground, the drone, the camera frustum.

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "active_hpe/common/pinhole_camera.h"
#include "active_hpe/sim/world_description.h"

namespace active_hpe::sim {

// Trunks (cylinders), canopies (translucent spheres) and the ground area, in `frame`.
visualization_msgs::MarkerArray worldMarkers(const WorldDescription& world, const std::string& frame);

// The drone as a body and four rotor discs, in the body frame.
visualization_msgs::MarkerArray droneMarkers(const std::string& body_frame, double arm_length, const ros::Time& stamp);

// The camera's view pyramid out to `depth`, in the optical camera frame.
visualization_msgs::Marker frustumMarker(const PinholeCamera& camera, double depth, const std::string& camera_frame,
                                         const ros::Time& stamp);

}  // namespace active_hpe::sim
