#pragma once
// One replanning cycle (Fast-Planner / EGO-Planner pipeline): kinodynamic A* on the inflated grid,
// a cubic B-spline fitted to its samples (knot span = the front end's sample interval), the
// B-spline optimizer on the ESDF (with an optional J_pose field), time re-allocation so that path
// speed and acceleration stay within the limits, and a last dense check that the curve stays in
// the map window. Each stage reports why it failed; nothing unchecked is returned as a success.

#include <optional>
#include <string>

#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/bspline_optimizer.h"
#include "active_hpe/planning/field_interfaces.h"
#include "active_hpe/planning/kinodynamic_astar.h"
#include "active_hpe/planning/uniform_bspline.h"

namespace active_hpe::planning {

struct TrajectoryPlannerConfig {
  // One pair of limits for both stages (they overwrite front_end's and optimizer's).
  double max_velocity = 2.0;      // m/s, path speed
  double max_acceleration = 3.0;  // m/s^2, magnitude
  KinodynamicAstarConfig front_end;  // front_end.sample_interval is the B-spline knot span
  BsplineOptimizerConfig optimizer;

  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct PlanningProblem {
  Eigen::Vector3d start_position, start_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_position, goal_velocity = Eigen::Vector3d::Zero();
};

enum class PlanStatus {
  kSuccess,
  kFrontEndFailed,     // see front_end_status
  kOptimizationFailed, // see optimization_status
  kLeftTheMap,         // the optimised curve leaves the map window
};

const char* toString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kFrontEndFailed;
  AstarStatus front_end_status = AstarStatus::kNoPath;
  OptimizationStatus optimization_status = OptimizationStatus::kInvalidInput;
  std::optional<UniformBspline> trajectory;  // set on success only
  double min_clearance = 0.0;                // m, of the optimizer's dense check
  int optimizer_iterations = 0;
  std::string message;                       // the optimizer's, on its failure
  bool ok() const { return status == PlanStatus::kSuccess; }
};

class TrajectoryPlanner {
 public:
  explicit TrajectoryPlanner(const TrajectoryPlannerConfig& config = {});
  const TrajectoryPlannerConfig& config() const { return config_; }

  PlanResult plan(const mapping::OccupancyGrid& grid, const DistanceField& distance, const PlanningProblem& problem,
                  const FieldCost* field = nullptr);

  // The two stages, for callers that time or inspect them separately (plan() = both).
  AstarResult searchFrontEnd(const mapping::OccupancyGrid& grid, const PlanningProblem& problem);
  PlanResult optimizeFrontEndPath(const mapping::OccupancyGrid& grid, const DistanceField& distance,
                                  const AstarResult& front_end, const FieldCost* field = nullptr) const;

 private:
  static TrajectoryPlannerConfig withSharedLimits(TrajectoryPlannerConfig config);

  TrajectoryPlannerConfig config_;
  KinodynamicAstar astar_;
  BsplineOptimizer optimizer_;
};

}  // namespace active_hpe::planning
