#include <gtest/gtest.h>

#include <cmath>

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/esdf_distance_field.h"
#include "active_hpe/planning/trajectory_clearance.h"
#include "active_hpe/planning/trajectory_planner.h"
#include "analytic_fields.h"

using namespace active_hpe::planning;
using active_hpe::mapping::EsdfMap;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;
using active_hpe::planning::test::CylinderField;

namespace {

// Three trunks (infinite cylinders) across the straight line from (0, 0, 1.5) to (10, 0, 1.5),
// mapped into a 0.1 m grid whose ESDF the planner uses; the analytic field is the truth.
struct Scene {
  Scene() : truth({{{3.0, 0.05}, 0.3}, {{5.5, -0.3}, 0.25}, {{7.5, 0.4}, 0.3}}), grid(makeConfig()) {
    grid.moveWindowTo(Eigen::Vector3d(5.0, 0.0, 1.5));
    const Eigen::Vector3d lo = grid.windowMinCorner(), hi = grid.windowMaxCorner();
    const double r = grid.resolution();
    Eigen::Vector3d unused;
    for (double x = lo.x() + r / 2; x < hi.x(); x += r)
      for (double y = lo.y() + r / 2; y < hi.y(); y += r)
        if (truth.distanceWithGradient({x, y, 0.0}, &unused) <= r * std::sqrt(0.5))
          for (double z = lo.z() + r / 2; z < hi.z(); z += r) grid.setOccupied({x, y, z});
    esdf.update(grid);
  }
  static OccupancyGridConfig makeConfig() {
    OccupancyGridConfig config;
    config.resolution = 0.1;
    config.window_size = Eigen::Vector3d(14.0, 6.0, 3.0);
    config.inflation_radius = 0.2;
    return config;
  }
  CylinderField truth;
  OccupancyGrid grid;
  EsdfMap esdf;
};

}  // namespace

TEST(TrajectoryPlanner, PlansAClearFeasibleTrajectoryThroughTrunks) {
  const Scene scene;
  const EsdfDistanceField distance(scene.esdf);
  TrajectoryPlanner planner;
  PlanningProblem problem;
  problem.start_position = Eigen::Vector3d(0.0, 0.0, 1.5);
  problem.goal_position = Eigen::Vector3d(10.0, 0.0, 1.5);
  const PlanResult result = planner.plan(scene.grid, distance, problem);
  ASSERT_TRUE(result.ok()) << toString(result.status) << " / " << toString(result.front_end_status) << " / "
                           << toString(result.optimization_status) << ": " << result.message;
  const UniformBspline& trajectory = *result.trajectory;
  // Clear of the true trunks along the whole curve (not only at control points).
  EXPECT_GT(minimumClearance(trajectory, scene.truth, 0.01), 0.1);
  // Starts at the start at rest, ends near the goal at rest.
  EXPECT_LT((trajectory.evaluate(0.0) - problem.start_position).norm(), 0.05);
  EXPECT_LT((trajectory.evaluate(trajectory.duration()) - problem.goal_position).norm(), 0.3);
  EXPECT_LT(trajectory.evaluateDerivative(0.0, 1).norm(), 0.1);
  EXPECT_LT(trajectory.evaluateDerivative(trajectory.duration(), 1).norm(), 0.1);
  // Path speed and acceleration magnitude within the limits everywhere.
  const TrajectoryPlannerConfig& config = planner.config();
  for (double t = 0.0; t <= trajectory.duration(); t += 0.005) {
    EXPECT_LE(trajectory.evaluateDerivative(t, 1).norm(), config.max_velocity + 1e-9);
    EXPECT_LE(trajectory.evaluateDerivative(t, 2).norm(), config.max_acceleration + 1e-9);
  }
}

TEST(TrajectoryPlanner, ReportsTheFrontEndsReason) {
  const Scene scene;
  const EsdfDistanceField distance(scene.esdf);
  TrajectoryPlanner planner;
  PlanningProblem problem;
  problem.start_position = Eigen::Vector3d(0.0, 0.0, 1.5);
  problem.goal_position = Eigen::Vector3d(3.0, 0.05, 1.5);  // inside the first trunk
  const PlanResult result = planner.plan(scene.grid, distance, problem);
  EXPECT_EQ(result.status, PlanStatus::kFrontEndFailed);
  EXPECT_EQ(result.front_end_status, AstarStatus::kGoalInCollision);
  EXPECT_FALSE(result.trajectory.has_value());
}

TEST(TrajectoryPlanner, HandlesAVeryShortHop) {
  // Fewer front-end samples than a cubic needs for one free control point: resampled, still planned.
  const Scene scene;
  const EsdfDistanceField distance(scene.esdf);
  TrajectoryPlanner planner;
  PlanningProblem problem;
  problem.start_position = Eigen::Vector3d(0.0, -2.0, 1.5);
  problem.goal_position = Eigen::Vector3d(0.3, -2.0, 1.5);
  const PlanResult result = planner.plan(scene.grid, distance, problem);
  ASSERT_TRUE(result.ok()) << toString(result.status) << ": " << result.message;
  EXPECT_LT((result.trajectory->evaluate(result.trajectory->duration()) - problem.goal_position).norm(), 0.3);
}

TEST(TrajectoryPlanner, ValidatesItsConfig) {
  TrajectoryPlannerConfig config;
  config.max_velocity = -1.0;
  EXPECT_THROW(TrajectoryPlanner{config}, std::invalid_argument);
  config = TrajectoryPlannerConfig();
  config.optimizer.check_spacing = 0.0;
  EXPECT_THROW(TrajectoryPlanner{config}, std::invalid_argument);
}
