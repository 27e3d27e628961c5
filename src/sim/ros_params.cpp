#include "ros_params.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "active_hpe/ros/param_reader.h"

namespace active_hpe::sim {
namespace {

// The colour intrinsics (width, height, fx, fy, cx, cy) of the camera simulator's parameter file; a key
// it does not set keeps `camera`'s value. Its other keys are the camera simulator's own (it refuses
// those it does not know).
PinholeCamera readCameraIntrinsics(const std::string& path, PinholeCamera camera) {
  YAML::Node file;
  try {
    file = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("cannot read " + path + ": " + e.what());
  }
  if (!file.IsMap()) throw std::invalid_argument(path + " is not a YAML map of parameters");
  auto read = [&](const char* key, auto& value) {
    if (!file[key]) return;
    try {
      value = file[key].as<std::decay_t<decltype(value)>>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(path + ": '" + key + "' must be a number");
    }
  };
  read("width", camera.width);
  read("height", camera.height);
  read("fx", camera.fx);
  read("fy", camera.fy);
  read("cx", camera.cx);
  read("cy", camera.cy);
  return camera;
}

}  // namespace

void SimNodeSettings::validate() const {
  auto positive = [](double value, const std::string& name) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw std::invalid_argument("SimNodeSettings." + name + " must be > 0, got " + std::to_string(value));
    }
  };
  positive(tick_rate, "tick_rate");
  positive(odom_rate, "odom_rate");
  positive(marker_rate, "marker_rate");
  positive(frustum_depth, "frustum_depth");
  positive(collision_radius, "collision_radius");
  if (!std::isfinite(subject_target_height)) throw std::invalid_argument("SimNodeSettings.subject_target_height must be finite");
  if (initial_pose && !initial_pose->allFinite()) throw std::invalid_argument("SimNodeSettings.initial_pose must be finite");
  if (!depth_mount_offset.allFinite()) throw std::invalid_argument("SimNodeSettings.depth_mount_offset must be finite");
  if (!(std::abs(depth_mount_pitch) < M_PI_2))
    throw std::invalid_argument("SimNodeSettings.depth_mount_pitch must be within (-pi/2, pi/2), got " +
                                std::to_string(depth_mount_pitch));
  for (const std::string* frame : {&world_frame, &body_frame, &camera_frame, &depth_camera_frame})
    if (frame->empty()) throw std::invalid_argument("SimNodeSettings: a frame name is empty");
  if (depth_camera_frame == camera_frame)
    throw std::invalid_argument("SimNodeSettings.depth_camera_frame must differ from camera_frame");
}

SimNodeSettings loadSimNodeSettings(ParamReader& p) {
  SimNodeSettings s;

  QuadrotorParams& q = s.quadrotor;
  p.read("quadrotor/mass", q.mass);
  p.readVector("quadrotor/inertia_diagonal", q.inertia_diagonal);
  p.read("quadrotor/arm_length", q.arm_length);
  p.read("quadrotor/thrust_coefficient", q.thrust_coefficient);
  p.read("quadrotor/moment_coefficient", q.moment_coefficient);
  p.read("quadrotor/motor_time_constant", q.motor_time_constant);
  p.read("quadrotor/min_rpm", q.min_rpm);
  p.read("quadrotor/max_rpm", q.max_rpm);
  p.read("quadrotor/drag_coefficient", q.drag_coefficient);
  p.read("quadrotor/gravity", q.gravity);
  p.validate(q, "quadrotor");

  So3ControllerConfig& c = s.controller;
  p.readVector("controller/position_gain", c.position_gain);
  p.readVector("controller/velocity_gain", c.velocity_gain);
  p.readVector("controller/attitude_gain", c.attitude_gain);
  p.readVector("controller/angular_rate_gain", c.angular_rate_gain);
  p.read("controller/max_tilt", c.max_tilt);
  p.read("controller/max_acceleration", c.max_acceleration);
  p.validate(c, "controller");

  GimbalConfig& g = s.gimbal;
  p.read("gimbal/max_rate", g.max_rate);
  p.read("gimbal/max_pan_rate", g.max_pan_rate);
  p.read("gimbal/min_pitch", g.min_pitch);
  p.read("gimbal/max_pitch", g.max_pitch);
  p.readVector("gimbal/mount_offset", g.mount_offset);
  p.validate(g, "gimbal");

  SimClockConfig& k = s.clock;
  p.read("clock/step", k.step);
  p.read("clock/real_time_factor", k.real_time_factor);
  p.read("clock/max_steps_per_tick", k.max_steps_per_tick);
  p.read("clock/lockstep", k.lockstep);
  double camera_rate = 1.0 / k.frame_period;
  p.read("clock/camera_rate", camera_rate);
  if (!(camera_rate > 0.0)) p.fail("clock/camera_rate", "must be > 0");
  k.frame_period = 1.0 / camera_rate;
  p.read("clock/acknowledgers", k.acknowledgers);
  bool await_commands = false;
  p.read("clock/await_commands", await_commands);
  p.read("clock/ack_timeout", k.ack_timeout);
  p.read("clock/startup_timeout", k.startup_timeout);

  std::string camera_file;
  p.read("camera_file", camera_file);
  if (!camera_file.empty()) {
    if (!std::ifstream(camera_file)) p.fail("camera_file", "names no readable file: " + camera_file);
    try {
      s.camera = readCameraIntrinsics(camera_file, s.camera);
      s.camera.validate();
    } catch (const std::invalid_argument& e) {
      p.fail("camera_file", std::string("names a bad camera file: ") + e.what());
    }
  }

  p.read("tick_rate", s.tick_rate);
  p.read("odom_rate", s.odom_rate);
  // The commands answer the odometry (the trajectory server's lockstep trigger): one per odometry step.
  if (await_commands && s.odom_rate > 0.0)
    k.command_period = static_cast<double>(std::max<int64_t>(1, std::llround(1.0 / (s.odom_rate * k.step)))) * k.step;
  p.validate(k, "clock");
  p.read("marker_rate", s.marker_rate);
  p.read("frustum_depth", s.frustum_depth);
  p.read("world_file", s.world_file);
  if (!s.world_file.empty() && !std::ifstream(s.world_file)) p.fail("world_file", "names no readable file: " + s.world_file);
  if (p.has("initial_pose")) {
    Eigen::Vector4d pose;
    p.readVector("initial_pose", pose);
    s.initial_pose = pose;
  }
  p.read("subject_target_height", s.subject_target_height);
  p.read("collision_radius", s.collision_radius);
  p.read("world_frame", s.world_frame);
  p.read("body_frame", s.body_frame);
  p.read("camera_frame", s.camera_frame);
  p.read("depth_camera_frame", s.depth_camera_frame);
  p.readVector("depth_mount_offset", s.depth_mount_offset);
  p.read("depth_mount_pitch", s.depth_mount_pitch);
  p.validate(s, "");
  return s;
}

}  // namespace active_hpe::sim
