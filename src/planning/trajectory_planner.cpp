#include "active_hpe/planning/trajectory_planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_hpe/planning/sampled_path.h"
#include "active_hpe/planning/trajectory_clearance.h"

namespace active_hpe::planning {

void TrajectoryPlannerConfig::validate() const {
  if (!(max_velocity > 0.0) || !std::isfinite(max_velocity))
    throw std::invalid_argument("TrajectoryPlannerConfig.max_velocity must be finite and > 0, got " +
                                std::to_string(max_velocity));
  if (!(max_acceleration > 0.0) || !std::isfinite(max_acceleration))
    throw std::invalid_argument("TrajectoryPlannerConfig.max_acceleration must be finite and > 0, got " +
                                std::to_string(max_acceleration));
  front_end.validate();
  optimizer.validate();
  retiming.validate();
  observed_space.validate();
}

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kFrontEndFailed: return "front end failed";
    case PlanStatus::kOptimizationFailed: return "optimization failed";
    case PlanStatus::kLeftTheMap: return "trajectory leaves the map";
    case PlanStatus::kCannotStop: return "too fast to stop before unobserved space";
    case PlanStatus::kRetimedTooClose: return "re-timed trajectory too close to an obstacle";
  }
  return "unknown";
}

TrajectoryPlannerConfig TrajectoryPlanner::withSharedLimits(TrajectoryPlannerConfig config) {
  config.validate();
  config.front_end.max_velocity = config.optimizer.max_velocity = config.max_velocity;
  config.front_end.max_acceleration = config.optimizer.max_acceleration = config.max_acceleration;
  config.retiming.max_velocity = config.max_velocity;
  config.retiming.max_acceleration = config.max_acceleration;
  config.retiming.knot_span = config.front_end.sample_interval;
  config.front_end.observed_space = config.observed_space;
  return config;
}

TrajectoryPlanner::TrajectoryPlanner(const TrajectoryPlannerConfig& config)
    : config_(withSharedLimits(config)), astar_(config_.front_end), optimizer_(config_.optimizer) {}

AstarResult TrajectoryPlanner::searchFrontEnd(const mapping::OccupancyGrid& grid, const PlanningProblem& problem) {
  return astar_.search(grid, problem.start_position, problem.start_velocity, problem.goal_position,
                       problem.goal_velocity, problem.subject);
}

PlanResult TrajectoryPlanner::optimizeFrontEndPath(const mapping::OccupancyGrid& grid, const DistanceField& distance,
                                                   const AstarResult& front_end, CostTerms terms) const {
  PlanResult result;
  result.front_end_status = front_end.status;
  result.front_end_expanded = front_end.expanded_nodes;
  if (!front_end.ok()) return result;

  // At least 2 * degree + 1 control points, so that one is free: resample short paths finer.
  Eigen::Matrix3Xd samples = front_end.positions;
  double interval = front_end.sample_interval;
  const int min_intervals = 4;
  if (samples.cols() - 1 < min_intervals) {
    const UniformBspline linear(samples, 1, interval);
    interval = linear.duration() / min_intervals;
    samples.resize(3, min_intervals + 1);
    for (int k = 0; k <= min_intervals; ++k) samples.col(k) = linear.evaluate(k * interval);
  }
  const UniformBspline initial =
      UniformBspline::fit(samples, interval, front_end.start_velocity, front_end.start_acceleration,
                          front_end.end_velocity, front_end.end_acceleration);
  const Eigen::Matrix3Xd reference = initial.controlPoints();
  terms.reference = &reference;
  const OptimizationResult optimized = optimizer_.optimize(initial, distance, terms);
  result.optimization_status = optimized.status;
  result.min_clearance = optimized.min_clearance;
  result.optimizer_iterations = optimized.iterations;
  result.message = optimized.message;
  if (!optimized.ok()) {
    result.status = PlanStatus::kOptimizationFailed;
    return result;
  }
  // Inside the window first: what follows samples the whole curve.
  if (!staysInWindow(*optimized.trajectory, grid)) {
    result.status = PlanStatus::kLeftTheMap;
    return result;
  }
  // The curve to re-time and its samples, which the observed-space check walks too.
  const UniformBspline* path = &*optimized.trajectory;
  const double spacing = config_.retiming.sample_spacing;
  SampledPath path_samples = samplePath(*path, spacing);
  if (config_.observed_space.enabled) {
    std::optional<double> unobserved = firstUnobservedArcLength(path_samples, grid, config_.observed_space);
    // The optimizer knows nothing of unobserved space: where it cut into it sooner than the front
    // end's route (which kept to observed space near the start), that route is flown if it is clear.
    if (unobserved) {
      SampledPath route = samplePath(initial, spacing);
      const std::optional<double> route_unobserved = firstUnobservedArcLength(route, grid, config_.observed_space);
      const bool route_goes_farther =
          !route_unobserved || *route_unobserved > *unobserved + config_.observed_space.stop_margin;
      if (route_goes_farther &&
          minimumClearance(initial, distance, config_.optimizer.check_spacing) >= config_.optimizer.min_clearance) {
        path = &initial;
        path_samples = std::move(route);
        unobserved = route_unobserved;
      }
    }
    if (unobserved) result.observed_stop = std::max(0.0, *unobserved - config_.observed_space.stop_margin);
  }
  RetimingResult retimed = retimeAlongPath(*path, std::move(path_samples), config_.retiming, result.observed_stop);
  if (!retimed.ok()) {
    result.status = retimed.status == RetimingStatus::kCannotStop ? PlanStatus::kCannotStop
                                                                  : PlanStatus::kOptimizationFailed;
    result.message = std::string("re-timing: ") + toString(retimed.status);
    return result;
  }
  UniformBspline trajectory = std::move(*retimed.trajectory);
  // The re-timed fit follows the optimised path closely but not exactly: check it again.
  result.min_clearance = minimumClearance(trajectory, distance, config_.optimizer.check_spacing);
  if (result.min_clearance < config_.optimizer.min_clearance) {
    result.status = PlanStatus::kRetimedTooClose;
    return result;
  }
  if (!staysInWindow(trajectory, grid)) {
    result.status = PlanStatus::kLeftTheMap;
    return result;
  }
  result.status = PlanStatus::kSuccess;
  result.trajectory = std::move(trajectory);
  return result;
}

bool TrajectoryPlanner::staysInWindow(const UniformBspline& path, const mapping::OccupancyGrid& grid) const {
  return forEachSampleAlong(path, config_.optimizer.check_spacing,
                            [&](double, const Eigen::Vector3d& p) { return grid.inWindow(p); });
}

PlanResult TrajectoryPlanner::plan(const mapping::OccupancyGrid& grid, const DistanceField& distance,
                                   const PlanningProblem& problem, const FieldCost* field) {
  CostTerms terms;
  terms.field = field;
  terms.subject = problem.subject;
  return optimizeFrontEndPath(grid, distance, searchFrontEnd(grid, problem), terms);
}

}  // namespace active_hpe::planning
