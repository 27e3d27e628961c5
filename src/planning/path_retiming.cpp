#include "active_hpe/planning/path_retiming.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "active_hpe/planning/sampled_path.h"

namespace active_hpe::planning {
namespace {

constexpr double kStill = 1e-6;      // m/s: slower counts as standing still

// The constant-acceleration stretch between two profile samples.
struct ProfileSegment {
  double start_speed, acceleration;
  double distanceAfter(double dt) const { return start_speed * dt + 0.5 * acceleration * dt * dt; }
};

}  // namespace

void RetimingConfig::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("RetimingConfig." + what);
  };
  require(max_velocity > 0.0 && std::isfinite(max_velocity), "max_velocity must be finite and > 0");
  require(max_acceleration > 0.0 && std::isfinite(max_acceleration), "max_acceleration must be finite and > 0");
  require(normal_acceleration_share > 0.0 && normal_acceleration_share < 1.0, "normal_acceleration_share must be in (0, 1)");
  require(limit_margin > 0.0 && limit_margin <= 1.0, "limit_margin must be in (0, 1]");
  require(sample_spacing > 0.0 && std::isfinite(sample_spacing), "sample_spacing must be finite and > 0");
  require(knot_span > 0.0 && std::isfinite(knot_span), "knot_span must be finite and > 0");
  require(max_intervals >= 4, "max_intervals must be >= 4");
}

const char* toString(RetimingStatus status) {
  switch (status) {
    case RetimingStatus::kSuccess: return "success";
    case RetimingStatus::kCannotStop: return "too fast to stop in time";
    case RetimingStatus::kInvalidInput: return "not a 3-D spline, or a degenerate profile";
  }
  return "unknown";
}

namespace {

// The speed profile at `margin` of both limits, fitted (see the header); the spline's status otherwise.
RetimingResult fitProfile(const UniformBspline& spline, const SampledPath& path, const RetimingConfig& config,
                          double margin, std::optional<double> stop_at) {
  RetimingResult result;
  int n = path.size();
  if (stop_at)
    while (n > 1 && path.arc_lengths[n - 1] > *stop_at) --n;
  const bool truncated = n < path.size();
  const double max_velocity = margin * config.max_velocity;
  const double max_acceleration = margin * config.max_acceleration;

  // Speed ceilings from the velocity limit and the curvature; the tangential acceleration each
  // sample has left once turning at its ceiling speed took its share. A start faster than the
  // margin's ceiling (still within the limit) may slow down to it at that tangential rate.
  const double start_speed = path.velocities.front().norm();
  std::vector<double> speed(n), tangential(n);
  // d^2 p / ds^2 from the turn of the direction between neighbouring samples: geometric, so it
  // stays bounded where the original spline nearly stands still (its own derivatives would not).
  std::vector<Eigen::Vector3d> curvature(n, Eigen::Vector3d::Zero());
  for (int k = 0; k < n; ++k) {
    const int before = std::max(0, k - 1), after = std::min(path.size() - 1, k + 1);
    const double ds = path.arc_lengths[after] - path.arc_lengths[before];
    if (ds > 1e-9) curvature[k] = (path.directions[after] - path.directions[before]) / ds;
    const double kappa = curvature[k].norm();
    const double slowing_from_start =
        std::sqrt(std::max(0.0, start_speed * start_speed - 2.0 * max_acceleration * path.arc_lengths[k]));
    const double velocity_ceiling = std::max(max_velocity, std::min(config.max_velocity, slowing_from_start));
    speed[k] = kappa > 0.0
                   ? std::min(velocity_ceiling, std::sqrt(config.normal_acceleration_share * max_acceleration / kappa))
                   : velocity_ceiling;
    const double normal = speed[k] * speed[k] * kappa;
    tangential[k] = std::sqrt(std::max(0.0, max_acceleration * max_acceleration - normal * normal));
  }
  double end_speed = std::min(speed[n - 1], path.velocities[n - 1].norm());
  if (truncated) end_speed = 0.0;
  else if (stop_at)
    end_speed = std::min(end_speed, std::sqrt(2.0 * tangential[n - 1] * std::max(0.0, *stop_at - path.arc_lengths[n - 1])));
  speed[n - 1] = end_speed;

  // Backward pass (able to brake for what comes), then forward from the start's actual speed.
  double braking = end_speed;  // the fastest start that can still reach the end speed, ceilings aside
  for (int k = n - 2; k >= 0; --k) {
    const double ds = path.arc_lengths[k + 1] - path.arc_lengths[k];
    speed[k] = std::min(speed[k], std::sqrt(speed[k + 1] * speed[k + 1] + 2.0 * tangential[k] * ds));
    braking = std::sqrt(braking * braking + 2.0 * tangential[k] * ds);
  }
  if (stop_at && start_speed > braking * (1.0 + 1e-3) + 1e-3) {
    result.status = RetimingStatus::kCannotStop;
    return result;
  }
  speed[0] = start_speed;  // the state the vehicle is in, whatever the ceiling
  for (int k = 0; k + 1 < n; ++k) {
    const double ds = path.arc_lengths[k + 1] - path.arc_lengths[k];
    speed[k + 1] = std::min(speed[k + 1], std::sqrt(speed[k] * speed[k] + 2.0 * tangential[k] * ds));
  }

  // New times: constant acceleration between samples.
  std::vector<double> time(n, 0.0);
  for (int k = 0; k + 1 < n; ++k) {
    const double ds = path.arc_lengths[k + 1] - path.arc_lengths[k];
    time[k + 1] = time[k] + (ds > 0.0 ? 2.0 * ds / std::max(speed[k] + speed[k + 1], kStill) : 0.0);
  }
  const auto segment = [&](int k) {
    const double dt = time[k + 1] - time[k];
    return ProfileSegment{speed[k], dt > 0.0 ? (speed[k + 1] - speed[k]) / dt : 0.0};
  };

  // Uniform samples of the re-timed path, at the positions of the original spline.
  const double duration = time[n - 1];
  if (!std::isfinite(duration) || duration > config.max_intervals * config.knot_span) return result;
  const int intervals = std::max(4, static_cast<int>(std::ceil(duration / config.knot_span - 1e-9)));
  const double interval = duration > 0.0 ? duration / intervals : config.knot_span;
  Eigen::MatrixXd samples(3, intervals + 1);
  int k = 0;
  for (int j = 0; j <= intervals; ++j) {
    const double tau = std::min(j * interval, duration);
    while (k + 2 < n && time[k + 1] < tau) ++k;
    double t = path.times[0];
    if (n > 1) {
      const double s0 = path.arc_lengths[k], ds = path.arc_lengths[k + 1] - s0;
      const double s = std::clamp(s0 + segment(k).distanceAfter(tau - time[k]), s0, s0 + ds);
      t = path.times[k] + (ds > 0.0 ? (path.times[k + 1] - path.times[k]) * (s - s0) / ds : 0.0);
    }
    samples.col(j) = spline.evaluate(t);
  }
  const auto acceleration_at = [&](int sample, double tangential_rate) -> Eigen::VectorXd {
    return tangential_rate * path.directions[sample] + curvature[sample] * speed[sample] * speed[sample];
  };
  const Eigen::VectorXd start_velocity = speed[0] * path.directions[0];
  const Eigen::VectorXd end_velocity = speed[n - 1] * path.directions[n - 1];
  const Eigen::VectorXd start_acceleration = acceleration_at(0, n > 1 ? segment(0).acceleration : 0.0);
  const Eigen::VectorXd end_acceleration = acceleration_at(n - 1, n > 1 ? segment(n - 2).acceleration : 0.0);
  result.trajectory =
      UniformBspline::fit(samples, interval, start_velocity, start_acceleration, end_velocity, end_acceleration);
  result.status = RetimingStatus::kSuccess;
  result.length = path.arc_lengths[n - 1];
  return result;
}

}  // namespace

RetimingResult retimeAlongPath(const UniformBspline& spline, const RetimingConfig& config, std::optional<double> stop_at) {
  config.validate();
  if (spline.dimension() != 3) return RetimingResult{};
  return retimeAlongPath(spline, samplePath(spline, config.sample_spacing), config, stop_at);
}

RetimingResult retimeAlongPath(const UniformBspline& spline, SampledPath path, const RetimingConfig& config,
                               std::optional<double> stop_at) {
  config.validate();
  if (spline.dimension() != 3 || path.size() == 0) return RetimingResult{};
  // Where the fit's convex-hull bound still exceeds a limit, the profile is made slower and fitted
  // again rather than slowing the fit uniformly: that would also scale the start velocity, the
  // vehicle's own, and the tracking controller would meet a velocity step at every replan.
  constexpr int kRefits = 4;
  double margin = config.limit_margin;
  RetimingResult result = fitProfile(spline, path, config, margin, stop_at);
  // A path of only a few samples (shorter than a few sample spacings: the hop to the viewpoint the
  // vehicle hovers at) whose profile failed is sampled finer: two ends at rest leave no sample where
  // it could move. The finer spacing keeps the count bounded (it grows as the spacing shrinks).
  constexpr int kMinSegments = 8, kMaxSamples = 4096;
  const double length = path.arc_lengths.back();
  if (result.status == RetimingStatus::kInvalidInput && path.size() <= kMinSegments && length > 0.0) {
    path = samplePath(spline, std::max(length / (2 * kMinSegments), config.sample_spacing * path.size() / kMaxSamples));
    result = fitProfile(spline, path, config, margin, stop_at);
  }
  if (!result.ok()) return result;
  double scale = result.trajectory->timeScaleForLimits(config.max_velocity, config.max_acceleration);
  for (int refit = 0; refit < kRefits && scale > 1.0; ++refit) {
    margin /= scale * scale;  // velocities scale with 1 / scale, accelerations with its square
    RetimingResult slower = fitProfile(spline, path, config, margin, stop_at);
    if (!slower.ok()) break;  // e.g. braking too gently now to stop in time: keep the faster profile
    const double slower_scale = slower.trajectory->timeScaleForLimits(config.max_velocity, config.max_acceleration);
    if (slower_scale >= scale) break;  // the excess is at the start itself, where the profile is fixed
    result = std::move(slower);
    scale = slower_scale;
  }
  // The last resort (the start itself beyond what the limits allow): the uniform slow-down.
  if (scale > 1.0) result.trajectory = result.trajectory->reallocatedForLimits(config.max_velocity, config.max_acceleration);
  return result;
}

}  // namespace active_hpe::planning
