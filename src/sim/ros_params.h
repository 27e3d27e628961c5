#pragma once
// ROS parameters of QuadrotorSimNodelet -> the library Configs. Every bad or ill-typed parameter
// throws std::invalid_argument naming it (the nodelet reports it with NODELET_FATAL and stops). The
// reads here are the nodelet's list of keys: the ParamReader records them, and the nodelet then
// refuses any other key (ParamReader::refuseUnknown).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "active_hpe/common/pinhole_camera.h"
#include "active_hpe/ros/param_reader.h"
#include "active_hpe/sim/gimbal.h"
#include "active_hpe/sim/quadrotor_dynamics.h"
#include "active_hpe/sim/sim_clock.h"
#include "active_hpe/sim/so3_controller.h"

namespace active_hpe::sim {

struct SimNodeSettings {
  QuadrotorParams quadrotor;
  So3ControllerConfig controller;
  GimbalConfig gimbal;
  SimClockConfig clock;
  PinholeCamera camera;                 // for the rviz frustum: ~camera_file, the camera simulator's
                                        // parameter file (config/camera.yaml), whose intrinsics these are
  double tick_rate = 500.0;             // wall Hz of the loop that steps the physics and publishes /clock
  double odom_rate = 100.0;             // sim Hz of odometry and tf
  double marker_rate = 10.0;            // sim Hz of the drone and frustum markers
  double frustum_depth = 2.0;           // m
  std::string world_file;               // world description YAML; empty: an empty world
  std::optional<Eigen::Vector4d> initial_pose;  // x, y, z, yaw; unset: the world's drone_start
  double subject_target_height = 1.0;   // m above the person's root the gimbal centres
  double collision_radius = 0.25;       // m: closer to an obstacle is reported as a collision
  std::string world_frame = "world", body_frame = "base_link", camera_frame = "camera";
  // The depth camera: fixed to the body, looking forward (along base_link's x) and depth_mount_pitch
  // down, so that it sees where the vehicle flies while the gimbal's colour camera frames the subject.
  std::string depth_camera_frame = "depth_camera";
  Eigen::Vector3d depth_mount_offset = Eigen::Vector3d(0.12, 0.0, 0.0);  // m in base_link
  double depth_mount_pitch = 0.0;                                         // rad, positive down

  void validate() const;
};

SimNodeSettings loadSimNodeSettings(ParamReader& params);

}  // namespace active_hpe::sim
