#pragma once
// One replanning cycle (Fast-Planner / EGO-Planner pipeline): kinodynamic A* on the inflated grid,
// a cubic B-spline fitted to its samples (knot span = the front end's sample interval), the
// B-spline optimizer on the ESDF (with an optional J_pose field), time re-allocation along the path
// so that path speed and acceleration stay within the limits (path_retiming.h) and, with
// observed_space enabled, the trajectory ends at rest before the first space the sensor has not
// observed (observed_space.h; the front end's own route is flown instead where the optimizer cut
// into such space sooner), then a last dense check that the re-timed curve keeps its clearance and
// stays in the map window. Each stage reports why it failed; nothing unchecked is returned as
// a success.

#include <optional>
#include <string>

#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/bspline_optimizer.h"
#include "active_hpe/planning/field_interfaces.h"
#include "active_hpe/planning/kinodynamic_astar.h"
#include "active_hpe/planning/observed_space.h"
#include "active_hpe/planning/path_retiming.h"
#include "active_hpe/planning/subject_keep_out.h"
#include "active_hpe/planning/uniform_bspline.h"

namespace active_hpe::planning {

struct TrajectoryPlannerConfig {
  // One pair of limits for every stage (they overwrite front_end's, optimizer's and retiming's);
  // observed_space overwrites front_end's too.
  double max_velocity = 2.0;      // m/s, path speed
  double max_acceleration = 3.0;  // m/s^2, magnitude
  KinodynamicAstarConfig front_end;  // front_end.sample_interval is the B-spline knot span (also retiming's)
  BsplineOptimizerConfig optimizer;
  RetimingConfig retiming;
  ObservedSpaceConfig observed_space;

  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct PlanningProblem {
  Eigen::Vector3d start_position, start_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_position, goal_velocity = Eigen::Vector3d::Zero();
  const SubjectKeepOut* subject = nullptr;  // the person being filmed, for the front end and the optimizer
};

enum class PlanStatus {
  kSuccess,
  kFrontEndFailed,     // see front_end_status
  kOptimizationFailed, // see optimization_status
  kLeftTheMap,         // the optimised curve leaves the map window
  kCannotStop,         // too fast to stop before the space the sensor has not observed
  kRetimedTooClose,    // the re-timed curve comes closer to an obstacle than min_clearance
};

const char* toString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kFrontEndFailed;
  AstarStatus front_end_status = AstarStatus::kNoPath;
  int front_end_expanded = 0;                // nodes the front end expanded
  OptimizationStatus optimization_status = OptimizationStatus::kInvalidInput;
  std::optional<UniformBspline> trajectory;  // set on success only
  double min_clearance = 0.0;                // m, of the optimizer's dense check
  // Arc length (m) of the optimised path at which the trajectory stops, short of space the sensor
  // has not observed; empty when it did not have to.
  std::optional<double> observed_stop;
  int optimizer_iterations = 0;
  std::string message;                       // the optimizer's, on its failure
  bool ok() const { return status == PlanStatus::kSuccess; }
};

class TrajectoryPlanner {
 public:
  explicit TrajectoryPlanner(const TrajectoryPlannerConfig& config = {});
  const TrajectoryPlannerConfig& config() const { return config_; }

  // field: J_pose (may be null); problem.subject: the subject's keep-out, for the front end and the
  // optimizer (may be null).
  PlanResult plan(const mapping::OccupancyGrid& grid, const DistanceField& distance, const PlanningProblem& problem,
                  const FieldCost* field = nullptr);

  // The two stages, for callers that time or inspect them separately (plan() = both).
  AstarResult searchFrontEnd(const mapping::OccupancyGrid& grid, const PlanningProblem& problem);
  // terms: the optional cost terms (their reference is the front end's path, set here).
  PlanResult optimizeFrontEndPath(const mapping::OccupancyGrid& grid, const DistanceField& distance,
                                  const AstarResult& front_end, CostTerms terms = {}) const;

 private:
  static TrajectoryPlannerConfig withSharedLimits(TrajectoryPlannerConfig config);
  bool staysInWindow(const UniformBspline& path, const mapping::OccupancyGrid& grid) const;

  TrajectoryPlannerConfig config_;
  KinodynamicAstar astar_;
  BsplineOptimizer optimizer_;
};

}  // namespace active_hpe::planning
