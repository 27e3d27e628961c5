#include "active_hpe/sim/so3_controller.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::sim {
namespace {

void requirePositive(const Eigen::Vector3d& gains, const std::string& field) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(gains[i]) && gains[i] > 0.0)) {
      throw std::invalid_argument("So3ControllerConfig." + field + " must be > 0 on every axis, got " +
                                  std::to_string(gains[i]));
    }
  }
}

Eigen::Vector3d vee(const Eigen::Matrix3d& skew) { return Eigen::Vector3d(skew(2, 1), skew(0, 2), skew(1, 0)); }

}  // namespace

void So3ControllerConfig::validate() const {
  requirePositive(position_gain, "position_gain");
  requirePositive(velocity_gain, "velocity_gain");
  requirePositive(attitude_gain, "attitude_gain");
  requirePositive(angular_rate_gain, "angular_rate_gain");
  if (!(max_tilt > 0.0 && max_tilt < M_PI_2)) {
    throw std::invalid_argument("So3ControllerConfig.max_tilt must be in (0, pi/2), got " + std::to_string(max_tilt));
  }
  if (!(std::isfinite(max_acceleration) && max_acceleration > 0.0)) {
    throw std::invalid_argument("So3ControllerConfig.max_acceleration must be > 0, got " +
                                std::to_string(max_acceleration));
  }
}

So3Controller::So3Controller(const So3ControllerConfig& config, const QuadrotorParams& params)
    : config_(config), params_(params) {
  config_.validate();
  params_.validate();
}

ThrustAndMoments So3Controller::compute(const QuadrotorState& state, const FlatOutput& reference) const {
  const double g = params_.gravity, m = params_.mass;
  // Position loop; the drag the vehicle will meet at the reference velocity is fed forward.
  Eigen::Vector3d acceleration = reference.acceleration +
                                 config_.position_gain.cwiseProduct(reference.position - state.position) +
                                 config_.velocity_gain.cwiseProduct(reference.velocity - state.velocity) +
                                 params_.drag_coefficient / m * reference.velocity;
  if (acceleration.norm() > config_.max_acceleration) acceleration *= config_.max_acceleration / acceleration.norm();
  Eigen::Vector3d force = m * (acceleration + Eigen::Vector3d(0.0, 0.0, g));
  // Tilt limit: keep the vertical part, shorten the horizontal part (never ask to push downwards).
  force.z() = std::max(force.z(), 0.1 * m * g);
  const double max_horizontal = force.z() * std::tan(config_.max_tilt);
  const double horizontal = force.head<2>().norm();
  if (horizontal > max_horizontal) force.head<2>() *= max_horizontal / horizontal;

  const Eigen::Matrix3d rotation = state.orientation.toRotationMatrix();
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d heading(std::cos(reference.yaw), std::sin(reference.yaw), 0.0);
  Eigen::Vector3d b2 = b3.cross(heading);
  if (b2.norm() < 1e-6) b2 = rotation.col(1);  // thrust along the heading: keep the current side axis
  b2.normalize();
  Eigen::Matrix3d desired;
  desired << b2.cross(b3), b2, b3;

  const Eigen::Vector3d attitude_error = 0.5 * vee(desired.transpose() * rotation - rotation.transpose() * desired);
  // Desired body rate: the yaw rate about world z, seen in the body frame.
  const Eigen::Vector3d desired_rate = rotation.transpose() * Eigen::Vector3d(0.0, 0.0, reference.yaw_rate);
  const Eigen::Vector3d rate_error = state.angular_velocity - desired_rate;
  const Eigen::Vector3d& inertia = params_.inertia_diagonal;
  const Eigen::Vector3d& w = state.angular_velocity;

  ThrustAndMoments command;
  command.thrust = force.dot(rotation.col(2));
  command.moments = inertia.cwiseProduct(-config_.attitude_gain.cwiseProduct(attitude_error) -
                                         config_.angular_rate_gain.cwiseProduct(rate_error)) +
                    w.cross(inertia.cwiseProduct(w));
  return command;
}

}  // namespace active_hpe::sim
