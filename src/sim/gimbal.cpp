#include "active_hpe/sim/gimbal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_hpe/common/angles.h"

namespace active_hpe::sim {

void GimbalConfig::validate() const {
  if (!(std::isfinite(max_rate) && max_rate > 0.0)) {
    throw std::invalid_argument("GimbalConfig.max_rate must be > 0, got " + std::to_string(max_rate));
  }
  if (!(std::isfinite(max_pan_rate) && max_pan_rate > 0.0)) {
    throw std::invalid_argument("GimbalConfig.max_pan_rate must be > 0, got " + std::to_string(max_pan_rate));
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

double yawToward(const Eigen::Vector3d& camera, const Eigen::Vector3d& target) {
  const Eigen::Vector3d d = target - camera;
  return std::atan2(d.y(), d.x());
}

Eigen::Matrix3d levelOpticalRotation(double yaw, double pitch) {
  // Optical axes of a level, forward-looking mount: x right = -y, y down = -z, z forward = x.
  Eigen::Matrix3d optical;
  optical.col(0) = -Eigen::Vector3d::UnitY();
  optical.col(1) = -Eigen::Vector3d::UnitZ();
  optical.col(2) = Eigen::Vector3d::UnitX();
  // A positive rotation about y turns x towards -z: the camera looks down.
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
             .toRotationMatrix() *
         optical;
}

Gimbal::Gimbal(const GimbalConfig& config, double initial_pitch, double initial_pan) : config_(config) {
  config_.validate();
  pitch_ = std::clamp(initial_pitch, config_.min_pitch, config_.max_pitch);
  pan_ = std::isfinite(initial_pan) ? active_hpe::wrapToPi(initial_pan) : 0.0;
}

void Gimbal::step(double target_pitch, double target_pan, double dt) {
  if (!(dt >= 0.0)) return;
  if (std::isfinite(target_pitch)) {
    const double target = std::clamp(target_pitch, config_.min_pitch, config_.max_pitch);
    const double max_change = config_.max_rate * dt;
    pitch_ += std::clamp(target - pitch_, -max_change, max_change);
  }
  if (std::isfinite(target_pan)) {
    const double max_change = config_.max_pan_rate * dt;
    pan_ = active_hpe::wrapToPi(pan_ + std::clamp(active_hpe::wrapToPi(target_pan - pan_), -max_change, max_change));
  }
}

Eigen::Isometry3d Gimbal::cameraInBody(const Eigen::Quaterniond& body_orientation) const {
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.translation() = config_.mount_offset;
  camera.linear() = body_orientation.toRotationMatrix().transpose() * levelOpticalRotation(pan_, pitch_);
  return camera;
}

}  // namespace active_hpe::sim
