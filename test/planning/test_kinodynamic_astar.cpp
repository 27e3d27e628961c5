#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/double_integrator_obvp.h"
#include "active_hpe/planning/kinodynamic_astar.h"

using namespace active_hpe::planning;
using active_hpe::mapping::OccupancyGrid;
using active_hpe::mapping::OccupancyGridConfig;

namespace {

// A 12 x 6 x 3 m window from (-1, -3, 0) to (11, 3, 3) at 0.1 m, inflated by 0.2 m.
OccupancyGrid makeGrid() {
  OccupancyGridConfig config;
  config.resolution = 0.1;
  config.window_size = Eigen::Vector3d(12.0, 6.0, 3.0);
  config.inflation_radius = 0.2;
  OccupancyGrid grid(config);
  grid.moveWindowTo(Eigen::Vector3d(5.0, 0.0, 1.5));
  return grid;
}

// Marks every cell centre of the box [lo, hi] occupied.
void fillBox(OccupancyGrid* grid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double r = grid->resolution();
  for (double x = lo.x() + r / 2; x < hi.x(); x += r)
    for (double y = lo.y() + r / 2; y < hi.y(); y += r)
      for (double z = lo.z() + r / 2; z < hi.z(); z += r) grid->setOccupied({x, y, z});
}

void expectPathFreeAndFeasible(const OccupancyGrid& grid, const AstarResult& result, const KinodynamicAstarConfig& config) {
  ASSERT_GE(result.positions.cols(), 2);
  for (int k = 0; k < result.positions.cols(); ++k) {
    EXPECT_FALSE(grid.isInflatedOccupied(result.positions.col(k))) << "sample " << k;
    EXPECT_TRUE(grid.inWindow(result.positions.col(k))) << "sample " << k;
  }
  // Mean speed between samples never exceeds the limit.
  for (int k = 0; k + 1 < result.positions.cols(); ++k)
    EXPECT_LE((result.positions.col(k + 1) - result.positions.col(k)).norm() / result.sample_interval,
              config.max_velocity * (1 + 1e-6));
}

}  // namespace

TEST(DoubleIntegratorObvp, QuarticRootsSatisfyThePolynomial) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-5.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double a = uniform(rng), b = uniform(rng), c = uniform(rng);
    double roots[4];
    const int count = solveDepressedQuartic(a, b, c, roots);
    for (int i = 0; i < count; ++i) {
      const double y = roots[i];
      EXPECT_NEAR(y * y * y * y + a * y * y + b * y + c, 0.0, 1e-7 * (1 + std::pow(std::fabs(y), 4)));
    }
    // Brute force: count sign changes on a fine grid; every one must have a root nearby.
    int sign_changes = 0;
    double previous = std::nan("");
    for (double y = -10.0; y <= 10.0; y += 1e-3) {
      const double value = y * y * y * y + a * y * y + b * y + c;
      if (std::isfinite(previous) && (value > 0) != (previous > 0)) ++sign_changes;
      previous = value;
    }
    EXPECT_GE(count, sign_changes) << a << " " << b << " " << c;
  }
}

TEST(DoubleIntegratorObvp, OptimalDurationMatchesBruteForceAndTrajectoryMeetsTheBoundary) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p0(uniform(rng), uniform(rng), uniform(rng)), p1(uniform(rng), uniform(rng), uniform(rng));
    const Eigen::Vector3d v0 = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)) / 3.0;
    const Eigen::Vector3d v1 = trial % 2 ? Eigen::Vector3d::Zero().eval() : Eigen::Vector3d(uniform(rng), 0, 0) / 3.0;
    const double min_duration = trial % 3 == 0 ? (p1 - p0).norm() / 2.0 : 0.0;
    const ObvpSolution solution = solveDoubleIntegratorObvp(p0, v0, p1, v1, 10.0, min_duration);
    double brute = std::numeric_limits<double>::infinity();
    for (double t = std::max(min_duration, 1e-3); t < 30.0; t += 1e-3)
      brute = std::min(brute, doubleIntegratorObvpCost(p0, v0, p1, v1, 10.0, t));
    EXPECT_LE(solution.cost, brute + 1e-9);
    EXPECT_NEAR(solution.cost, brute, 1e-3 * brute);
    EXPECT_GE(solution.duration, min_duration);

    const CubicSegment shot = doubleIntegratorObvpTrajectory(p0, v0, p1, v1, solution.duration);
    EXPECT_LT((shot.position(solution.duration) - p1).norm(), 1e-9);
    EXPECT_LT((shot.velocity(solution.duration) - v1).norm(), 1e-9);
    EXPECT_LT((shot.position(0) - p0).norm(), 1e-12);
    // Its integrated cost is the closed-form cost.
    double integral = 0.0;
    const int steps = 20000;
    for (int k = 0; k < steps; ++k)
      integral += shot.acceleration((k + 0.5) * solution.duration / steps).squaredNorm() * solution.duration / steps;
    EXPECT_NEAR(integral + 10.0 * solution.duration, solution.cost, 1e-5 * solution.cost);
  }
}

TEST(KinodynamicAstar, FreeSpaceReachesTheGoalAtRestWithinLimits) {
  OccupancyGrid grid = makeGrid();
  KinodynamicAstarConfig config;
  KinodynamicAstar astar(config);
  const Eigen::Vector3d start(0, 0, 1), goal(9, 1, 1.5);
  const AstarResult result = astar.search(grid, start, Eigen::Vector3d::Zero(), goal, Eigen::Vector3d::Zero());
  ASSERT_EQ(result.status, AstarStatus::kReachedGoal);
  EXPECT_LT((result.positions.col(0) - start).norm(), 1e-12);
  EXPECT_LT((result.positions.rightCols<1>() - goal).norm(), 1e-9);
  EXPECT_LT(result.end_velocity.norm(), 1e-9);
  EXPECT_NEAR(result.sample_interval * (result.positions.cols() - 1), result.duration, 1e-9);
  EXPECT_LE(result.sample_interval, config.sample_interval + 1e-12);
  // At least the straight line at full speed; admissible heuristic: found cost >= heuristic.
  EXPECT_GE(result.duration, (goal - start).norm() / config.max_velocity - 1e-9);
  double unused;
  EXPECT_GE(result.cost, astar.heuristic(start, Eigen::Vector3d::Zero(), goal, Eigen::Vector3d::Zero(), &unused) - 1e-9);
  expectPathFreeAndFeasible(grid, result, config);
}

// Nearest horizontal approach of a front-end path to the keep-out's axis.
double closestTo(const AstarResult& result, const SubjectKeepOut& keep_out) {
  double closest = 1e9;
  for (int k = 0; k < result.positions.cols(); ++k)
    closest = std::min(closest, keep_out.horizontalDistance(result.positions.col(k)));
  return closest;
}

TEST(KinodynamicAstar, GoesAroundTheSubjectsKeepOutAndLeavesItFromInside) {
  OccupancyGrid grid = makeGrid();
  KinodynamicAstarConfig config;
  KinodynamicAstar astar(config);
  const SubjectKeepOut keep_out({5, 0, 0}, {5, 0, 0}, 2.0);  // a person standing at (5, 0)
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // From in front of them to behind them: the straight line runs through the person.
  const AstarResult through = astar.search(grid, {2.5, 0.2, 1.5}, zero, {8.5, 0.2, 1.5}, zero);
  ASSERT_EQ(through.status, AstarStatus::kReachedGoal);
  EXPECT_LT(closestTo(through, keep_out), 0.5);
  const AstarResult around = astar.search(grid, {2.5, 0.2, 1.5}, zero, {8.5, 0.2, 1.5}, zero, &keep_out);
  ASSERT_EQ(around.status, AstarStatus::kReachedGoal) << toString(around.status);
  EXPECT_GE(closestTo(around, keep_out), 2.0 - 1e-6);
  expectPathFreeAndFeasible(grid, around, config);
  // A start the person has walked up to (1 m away) may back off, but never come closer.
  const AstarResult away = astar.search(grid, {4.0, 0.0, 1.5}, zero, {1.0, 0.0, 1.5}, zero, &keep_out);
  ASSERT_EQ(away.status, AstarStatus::kReachedGoal) << toString(away.status);
  EXPECT_GE(closestTo(away, keep_out), 1.0 - 1e-6);
  // A goal inside the keep-out is refused like a goal in collision.
  EXPECT_EQ(astar.search(grid, {1.0, 0.0, 1.5}, zero, {4.0, 0.0, 1.5}, zero, &keep_out).status,
            AstarStatus::kGoalInCollision);
}

TEST(KinodynamicAstar, FindsThePathThroughANarrowGap) {
  // A wall across the whole window at x in [4.5, 4.8] with one 0.8 m wide, full-height gap around
  // y = 1.6: with 0.2 m inflation the free corridor is 0.4 m wide, off the straight line.
  OccupancyGrid grid = makeGrid();
  fillBox(&grid, {4.5, -3.0, 0.0}, {4.8, 1.2, 3.0});
  fillBox(&grid, {4.5, 2.0, 0.0}, {4.8, 3.0, 3.0});
  KinodynamicAstarConfig config;
  config.heuristic_weight = 2.0;
  config.sample_interval = 0.02;  // dense samples, so that some fall inside the 0.3 m thick wall
  KinodynamicAstar astar(config);
  const AstarResult result =
      astar.search(grid, {1, 0, 1.5}, Eigen::Vector3d::Zero(), {8, 0, 1.5}, Eigen::Vector3d::Zero());
  ASSERT_EQ(result.status, AstarStatus::kReachedGoal) << toString(result.status);
  expectPathFreeAndFeasible(grid, result, config);
  bool crossed_in_gap = false;
  for (int k = 0; k < result.positions.cols(); ++k) {
    const Eigen::Vector3d p = result.positions.col(k);
    if (p.x() > 4.5 && p.x() < 4.8) {
      EXPECT_GT(p.y(), 1.2);
      EXPECT_LT(p.y(), 2.0);
      crossed_in_gap = true;
    }
  }
  EXPECT_TRUE(crossed_in_gap);
}

TEST(KinodynamicAstar, FailsCleanlyWhenTheGoalIsWalledOff) {
  // A closed box around the goal: reachable by no path, so the search runs out of nodes or space.
  OccupancyGrid grid = makeGrid();
  fillBox(&grid, {6.0, -1.0, 0.0}, {6.2, 1.0, 3.0});
  fillBox(&grid, {7.8, -1.0, 0.0}, {8.0, 1.0, 3.0});
  fillBox(&grid, {6.0, -1.0, 0.0}, {8.0, -0.8, 3.0});
  fillBox(&grid, {6.0, 0.8, 0.0}, {8.0, 1.0, 3.0});
  KinodynamicAstarConfig config;
  config.max_nodes = 5000;
  KinodynamicAstar astar(config);
  const AstarResult result = astar.search(grid, {1, 0, 1.5}, Eigen::Vector3d::Zero(), {7, 0, 1.5}, Eigen::Vector3d::Zero());
  EXPECT_EQ(result.status, AstarStatus::kNoPath);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.positions.cols(), 0);
  EXPECT_GT(result.expanded_nodes, 100);
  // The same search object works again afterwards (state is reset between searches).
  const AstarResult again = astar.search(grid, {1, 0, 1.5}, Eigen::Vector3d::Zero(), {4, 2, 1.5}, Eigen::Vector3d::Zero());
  EXPECT_EQ(again.status, AstarStatus::kReachedGoal);
}

TEST(KinodynamicAstar, ReportsStartAndGoalInCollisionGoalOutsideTheMapAndNonFiniteInput) {
  OccupancyGrid grid = makeGrid();
  fillBox(&grid, {3.0, -0.5, 0.0}, {3.5, 0.5, 3.0});
  KinodynamicAstar astar;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_EQ(astar.search(grid, {3.25, 0, 1}, zero, {8, 0, 1}, zero).status, AstarStatus::kStartInCollision);
  // Inside the inflation layer (0.1 m from the box) counts as collision too.
  EXPECT_EQ(astar.search(grid, {0, 0, 1}, zero, {3.6, 0, 1}, zero).status, AstarStatus::kGoalInCollision);
  EXPECT_EQ(astar.search(grid, {0, 0, 1}, zero, {30, 0, 1}, zero).status, AstarStatus::kGoalInCollision);
  const Eigen::Vector3d nan_velocity(std::nan(""), 0, 0);
  EXPECT_EQ(astar.search(grid, {0, 0, 1}, nan_velocity, {8, 0, 1}, zero).status, AstarStatus::kInvalidInput);
}

TEST(KinodynamicAstar, StopsAtTheHorizonWithAPartialPath) {
  OccupancyGrid grid = makeGrid();
  KinodynamicAstarConfig config;
  config.horizon = 3.0;
  config.shot_radius = 1.0;
  KinodynamicAstar astar(config);
  const AstarResult result = astar.search(grid, {0, 0, 1.5}, Eigen::Vector3d::Zero(), {9, 0, 1.5}, Eigen::Vector3d::Zero());
  ASSERT_EQ(result.status, AstarStatus::kReachedHorizon);
  const double reached = (result.positions.rightCols<1>() - Eigen::Vector3d(0, 0, 1.5)).norm();
  EXPECT_GE(reached, 3.0);
  EXPECT_LT(reached, 4.0);
}

TEST(KinodynamicAstar, RejectsBadConfig) {
  KinodynamicAstarConfig config;
  config.durations.clear();
  try {
    KinodynamicAstar{config};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("durations"), std::string::npos);
  }
}
