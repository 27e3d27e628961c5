#include "active_hpe/planning/trajectory_planner.h"

#include <cmath>
#include <stdexcept>
#include <string>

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
}

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kFrontEndFailed: return "front end failed";
    case PlanStatus::kOptimizationFailed: return "optimization failed";
    case PlanStatus::kLeftTheMap: return "trajectory leaves the map";
  }
  return "unknown";
}

TrajectoryPlannerConfig TrajectoryPlanner::withSharedLimits(TrajectoryPlannerConfig config) {
  config.validate();
  config.front_end.max_velocity = config.optimizer.max_velocity = config.max_velocity;
  config.front_end.max_acceleration = config.optimizer.max_acceleration = config.max_acceleration;
  return config;
}

TrajectoryPlanner::TrajectoryPlanner(const TrajectoryPlannerConfig& config)
    : config_(withSharedLimits(config)), astar_(config_.front_end), optimizer_(config_.optimizer) {}

AstarResult TrajectoryPlanner::searchFrontEnd(const mapping::OccupancyGrid& grid, const PlanningProblem& problem) {
  return astar_.search(grid, problem.start_position, problem.start_velocity, problem.goal_position,
                       problem.goal_velocity);
}

PlanResult TrajectoryPlanner::optimizeFrontEndPath(const mapping::OccupancyGrid& grid, const DistanceField& distance,
                                                   const AstarResult& front_end, const FieldCost* field) const {
  PlanResult result;
  result.front_end_status = front_end.status;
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
  const OptimizationResult optimized = optimizer_.optimize(initial, distance, &reference, field);
  result.optimization_status = optimized.status;
  result.min_clearance = optimized.min_clearance;
  result.optimizer_iterations = optimized.iterations;
  result.message = optimized.message;
  if (!optimized.ok()) {
    result.status = PlanStatus::kOptimizationFailed;
    return result;
  }
  UniformBspline trajectory =
      optimized.trajectory->reallocatedForLimits(config_.max_velocity, config_.max_acceleration);
  const bool inside = forEachSampleAlong(trajectory, config_.optimizer.check_spacing,
                                         [&](double, const Eigen::Vector3d& p) { return grid.inWindow(p); });
  if (!inside) {
    result.status = PlanStatus::kLeftTheMap;
    return result;
  }
  result.status = PlanStatus::kSuccess;
  result.trajectory = std::move(trajectory);
  return result;
}

PlanResult TrajectoryPlanner::plan(const mapping::OccupancyGrid& grid, const DistanceField& distance,
                                   const PlanningProblem& problem, const FieldCost* field) {
  return optimizeFrontEndPath(grid, distance, searchFrontEnd(grid, problem), field);
}

}  // namespace active_hpe::planning
