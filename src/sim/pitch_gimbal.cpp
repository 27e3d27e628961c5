#include "active_hpe/sim/pitch_gimbal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::sim {

void GimbalConfig::validate() const {
  if (!(std::isfinite(max_rate) && max_rate > 0.0)) {
    throw std::invalid_argument("GimbalConfig.max_rate must be > 0, got " + std::to_string(max_rate));
  }
  if (!(min_pitch >= -M_PI_2 && min_pitch < max_pitch)) {
    throw std::invalid_argument("GimbalConfig.min_pitch must be in [-pi/2, max_pitch), got " + std::to_string(min_pitch));
  }
  if (!(max_pitch <= M_PI_2)) {
    throw std::invalid_argument("GimbalConfig.max_pitch must be <= pi/2, got " + std::to_string(max_pitch));
  }
  if (!mount_offset.allFinite()) throw std::invalid_argument("GimbalConfig.mount_offset must be finite");
}

double pitchToward(const Eigen::Vector3d& camera, const Eigen::Vector3d& target) {
  const Eigen::Vector3d d = target - camera;
  return std::atan2(-d.z(), d.head<2>().norm());
}

double bodyPitch(const Eigen::Quaterniond& body_orientation) {
  const Eigen::Matrix3d r = body_orientation.toRotationMatrix();
  return std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
}

PitchGimbal::PitchGimbal(const GimbalConfig& config, double initial_pitch) : config_(config) {
  config_.validate();
  pitch_ = std::clamp(initial_pitch, config_.min_pitch, config_.max_pitch);
}

void PitchGimbal::step(double target_pitch, double dt) {
  if (!std::isfinite(target_pitch) || !(dt >= 0.0)) return;
  const double target = std::clamp(target_pitch, config_.min_pitch, config_.max_pitch);
  const double max_change = config_.max_rate * dt;
  pitch_ += std::clamp(target - pitch_, -max_change, max_change);
}

Eigen::Isometry3d PitchGimbal::cameraInBody(const Eigen::Quaterniond& body_orientation) const {
  const double joint = std::clamp(pitch_ - bodyPitch(body_orientation), config_.min_pitch, config_.max_pitch);
  // Optical axes in a level, forward-looking mount: x right = -y_body, y down = -z_body, z = x_body.
  Eigen::Matrix3d optical;
  optical.col(0) = -Eigen::Vector3d::UnitY();
  optical.col(1) = -Eigen::Vector3d::UnitZ();
  optical.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.translation() = config_.mount_offset;
  // A positive rotation about y turns x towards -z: the camera looks down.
  camera.linear() = Eigen::AngleAxisd(joint, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical;
  return camera;
}

}  // namespace active_hpe::sim
