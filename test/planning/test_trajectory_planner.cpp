#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/esdf_distance_field.h"
#include "active_hpe/planning/observed_space.h"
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

// A world without obstacles that the sensor has seen only inside a box, x in [-2, x_end) m and
// |y| < half_width m at 0.5-2.5 m of height, in Scene's grid: free there, unknown elsewhere.
struct ObservedBox {
  ObservedBox(double x_end, double half_width) : grid(Scene::makeConfig()), distance(esdf) {
    grid.moveWindowTo(Eigen::Vector3d(5.0, 0.0, 1.5));
    for (double x = -1.95; x < x_end; x += 0.1)
      for (double y = 0.05 - half_width; y < half_width; y += 0.1)
        for (double z = 0.55; z < 2.5; z += 0.1) grid.setFree({x, y, z});
    esdf.update(grid);
  }
  ObservedBox(const ObservedBox&) = delete;  // distance refers to esdf
  ObservedBox& operator=(const ObservedBox&) = delete;

  OccupancyGrid grid;
  EsdfMap esdf;
  EsdfDistanceField distance;
};

// From (0, 0, 1.5) moving at `speed` m/s along x, to (goal_x, 0, 1.5).
PlanningProblem alongX(double speed, double goal_x) {
  PlanningProblem problem;
  problem.start_position = Eigen::Vector3d(0.0, 0.0, 1.5);
  problem.start_velocity = Eigen::Vector3d(speed, 0.0, 0.0);
  problem.goal_position = Eigen::Vector3d(goal_x, 0.0, 1.5);
  return problem;
}

TrajectoryPlannerConfig withObservedSpace() {
  TrajectoryPlannerConfig config;
  config.observed_space.enabled = true;
  return config;
}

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
  // Path speed and acceleration magnitude within the limits everywhere, and, re-timed along the
  // path rather than slowed as a whole, cruising near the speed limit between the trunks.
  const TrajectoryPlannerConfig& config = planner.config();
  double top_speed = 0.0;
  for (double t = 0.0; t <= trajectory.duration(); t += 0.005) {
    EXPECT_LE(trajectory.evaluateDerivative(t, 1).norm(), config.max_velocity + 1e-9);
    EXPECT_LE(trajectory.evaluateDerivative(t, 2).norm(), config.max_acceleration + 1e-9);
    top_speed = std::max(top_speed, trajectory.evaluateDerivative(t, 1).norm());
  }
  EXPECT_GT(top_speed, 0.8 * config.max_velocity);
  EXPECT_FALSE(result.observed_stop);  // observed space is off by default
}

TEST(TrajectoryPlanner, WithObservedSpaceItStopsBeforeWhatTheSensorHasNotSeen) {
  // The sensor has seen free space up to x = 4 m (1.5 m to each side); beyond, nothing.
  const ObservedBox seen(4.0, 1.5);
  const PlanningProblem problem = alongX(1.0, 9.0);
  const TrajectoryPlannerConfig config = withObservedSpace();
  TrajectoryPlanner cautious(config);
  const PlanResult stopped = cautious.plan(seen.grid, seen.distance, problem);
  ASSERT_TRUE(stopped.ok()) << toString(stopped.status) << ": " << stopped.message;
  ASSERT_TRUE(stopped.observed_stop);
  EXPECT_NEAR(*stopped.observed_stop, 4.0 - config.observed_space.stop_margin, 0.1);
  const UniformBspline& trajectory = *stopped.trajectory;
  EXPECT_LT((trajectory.evaluateDerivative(0.0, 1) - problem.start_velocity).norm(), 0.05);  // from its state
  EXPECT_LT(trajectory.evaluate(trajectory.duration()).x(), 4.0 - config.observed_space.stop_margin + 0.05);
  EXPECT_LT(trajectory.evaluateDerivative(trajectory.duration(), 1).norm(), 0.05);  // at rest
  EXPECT_TRUE(remainsObserved(trajectory, 0.0, seen.grid, config.observed_space, 0.02));

  TrajectoryPlanner optimistic;  // observed space off: all the way
  const PlanResult through = optimistic.plan(seen.grid, seen.distance, problem);
  ASSERT_TRUE(through.ok());
  EXPECT_LT((through.trajectory->evaluate(through.trajectory->duration()) - problem.goal_position).norm(), 0.3);
}

// A field cost that only pulls the path towards the line y = 1.5 m.
struct PullTowardsPlusY : FieldCost {
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override {
    if (gradient) *gradient = Eigen::Vector3d(0.0, 2.0 * (p.y() - 1.5), 0.0);
    return (p.y() - 1.5) * (p.y() - 1.5);
  }
};

TEST(TrajectoryPlanner, WithObservedSpaceTheFrontEndsRouteIsFlownWhereTheOptimizerLeftIt) {
  // Observed: a corridor along x, 0.6 m to each side. The field drags the optimised curve out of it
  // sideways; the front end's route keeps inside.
  const ObservedBox seen(9.0, 0.6);
  const PlanningProblem problem = alongX(0.0, 6.0);
  TrajectoryPlannerConfig config = withObservedSpace();
  config.optimizer.field_weight = 20.0;
  TrajectoryPlanner planner(config);
  const PullTowardsPlusY pull;
  const PlanResult result = planner.plan(seen.grid, seen.distance, problem, &pull);
  ASSERT_TRUE(result.ok()) << toString(result.status) << ": " << result.message;
  EXPECT_TRUE(!result.observed_stop || *result.observed_stop > 4.0) << *result.observed_stop;
  EXPECT_TRUE(remainsObserved(*result.trajectory, 0.0, seen.grid, config.observed_space, 0.02));
  // Without observed space the optimised curve does leave the corridor.
  config.observed_space.enabled = false;
  TrajectoryPlanner optimistic(config);
  const PlanResult dragged = optimistic.plan(seen.grid, seen.distance, problem, &pull);
  ASSERT_TRUE(dragged.ok());
  double widest = 0.0;
  for (double t = 0.0; t <= dragged.trajectory->duration(); t += 0.01)
    widest = std::max(widest, dragged.trajectory->evaluate(t).y());
  EXPECT_GT(widest, 0.6 - config.observed_space.body_radius);
}

TEST(TrajectoryPlanner, WithObservedSpaceItRefusesWhatItCannotStopFor) {
  // Seen only 0.5 m ahead, at 2 m/s: no way to stop in time.
  const ObservedBox seen(0.5, 1.5);
  const PlanningProblem problem = alongX(2.0, 9.0);
  TrajectoryPlannerConfig config = withObservedSpace();
  // The front end already finds no way through observed space near the start...
  TrajectoryPlanner planner(config);
  const PlanResult result = planner.plan(seen.grid, seen.distance, problem);
  EXPECT_EQ(result.status, PlanStatus::kFrontEndFailed);
  EXPECT_FALSE(result.trajectory);
  // ...and, should it plan optimistically everywhere, the re-timing cannot stop in time either.
  config.front_end.observed_radius = 0.0;
  TrajectoryPlanner optimistic_front_end(config);
  const PlanResult late = optimistic_front_end.plan(seen.grid, seen.distance, problem);
  EXPECT_EQ(late.status, PlanStatus::kCannotStop);
  EXPECT_FALSE(late.trajectory);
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
