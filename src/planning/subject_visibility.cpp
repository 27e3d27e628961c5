#include "active_hpe/planning/subject_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "active_hpe/planning/margin_penalty.h"

namespace active_hpe::planning {

void SubjectVisibilityConfig::validate() const {
  auto requirePositive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string("SubjectVisibilityConfig.") + name + " must be finite and > 0, got " +
                                  std::to_string(value));
  };
  requirePositive(margin, "margin");
  requirePositive(spacing, "spacing");
  if (!(subject_clearance >= 0.0) || !std::isfinite(subject_clearance))
    throw std::invalid_argument("SubjectVisibilityConfig.subject_clearance must be finite and >= 0, got " +
                                std::to_string(subject_clearance));
}

SubjectVisibility::SubjectVisibility(const DistanceField& distance, const Eigen::Vector3d& look_at,
                                     const Eigen::Vector3d& velocity, double horizon,
                                     const SubjectVisibilityConfig& config)
    : distance_(distance), look_at_(look_at), velocity_(velocity), horizon_(horizon), config_(config) {
  config_.validate();
  if (!(horizon_ >= 0.0) || !std::isfinite(horizon_))
    throw std::invalid_argument("SubjectVisibility: horizon must be finite and >= 0, got " + std::to_string(horizon_));
}

Eigen::Vector3d SubjectVisibility::lookAt(double time) const {
  return look_at_ + std::clamp(time, 0.0, horizon_) * velocity_;
}

double SubjectVisibility::valueAndGradient(double time, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  gradient->setZero();
  const Eigen::Vector3d watched = lookAt(time);
  const double length = (p - watched).norm();
  if (length <= config_.subject_clearance + config_.spacing) return 0.0;
  const Eigen::Vector3d v = (p - watched) / length;
  // Samples b metres from the subject, x = s + b v: moving the vehicle swings the line about the
  // subject, x by (b / L)(I - v v^T), and along the line only adds or fades samples at its end, so
  // an obstacle on the line draws the vehicle neither towards itself nor away.
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - v * v.transpose();
  double cost = 0.0;
  Eigen::Vector3d distance_gradient;
  for (double b = config_.subject_clearance; b < length; b += config_.spacing) {
    const double d = distance_.distanceWithGradient(watched + b * v, &distance_gradient);
    double slope = 0.0;
    const double penalty = marginPenalty(d, config_.margin, &slope);
    if (penalty == 0.0) continue;
    const double fade = std::min(1.0, (length - b) / config_.spacing);
    cost += config_.spacing * fade * penalty;
    *gradient += config_.spacing * fade * slope * (b / length) * (across * distance_gradient);
    if (fade < 1.0) *gradient += penalty * v;  // d(spacing * fade)/dL = 1, dL/dp = v
  }
  return cost;
}

double SubjectVisibility::lineClearance(double time, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d watched = lookAt(time);
  const double length = (p - watched).norm();
  double clearance = std::numeric_limits<double>::infinity();
  if (length <= config_.subject_clearance + config_.spacing) return clearance;
  const Eigen::Vector3d v = (p - watched) / length;
  Eigen::Vector3d unused;
  for (double b = config_.subject_clearance; b < length; b += config_.spacing)
    clearance = std::min(clearance, distance_.distanceWithGradient(watched + b * v, &unused));
  return clearance;
}

}  // namespace active_hpe::planning
