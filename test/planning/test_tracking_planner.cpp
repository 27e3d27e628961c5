#include <gtest/gtest.h>

#include <cmath>

#include "active_hpe/planning/esdf_distance_field.h"
#include "active_hpe/planning/tracking_planner.h"
#include "active_hpe/planning/trajectory_execution.h"
#include "test_maps.h"

using namespace active_hpe::planning;
using active_hpe::mapping::MapSnapshot;

namespace {

const std::vector<double> kElevations{0.0, 20.0 * M_PI / 180.0, 40.0 * M_PI / 180.0};

// A 14 x 14 x 4 m window at 0.2 m around the subject at the origin, with one trunk at (-3, -3).
MapSnapshot makeMap() {
  MapSnapshot map = test::unknownMap(Eigen::Vector3d(14.0, 14.0, 4.0), Eigen::Vector3d(0.0, 0.0, 1.8));
  for (double z = 0.1; z < 3.6; z += 0.2)
    for (double dx = -0.2; dx <= 0.2; dx += 0.2)
      for (double dy = -0.2; dy <= 0.2; dy += 0.2) map.grid.setOccupied(Eigen::Vector3d(-3.0 + dx, -3.0 + dy, z));
  map.esdf.update(map.grid);
  return map;
}

// makeMap() with every other cell of the window observed free, but for a ball of `hole_radius`
// around `hole` (e.g. a viewpoint the camera has not seen).
MapSnapshot makeObservedMap(const Eigen::Vector3d& hole = Eigen::Vector3d::Constant(1e3), double hole_radius = 0.0) {
  MapSnapshot map = makeMap();
  test::observeWindowFree(&map.grid, [&](const Eigen::Vector3d& c) { return (c - hole).norm() <= hole_radius; });
  map.esdf.update(map.grid);
  return map;
}

// Good views only around world azimuth 90 deg (+y) for a camera at bearing 0.
FieldObservation goodAtPlus90(double stamp) {
  FieldObservation field;
  field.num_azimuth = 24;
  field.elevations = kElevations;
  field.errors.resize(24 * 3);
  for (int e = 0; e < 3; ++e)
    for (int a = 0; a < 24; ++a) {
      const double from_good = std::remainder(a * 15.0 - 90.0, 360.0);
      // Row 1 (20 deg) slightly better than the others.
      field.errors[e * 24 + a] = static_cast<float>((e == 1 ? 0.05 : 0.1) + 0.8 * std::min(1.0, std::abs(from_good) / 120.0));
    }
  field.camera_bearing = 0.0;
  field.stamp = stamp;
  return field;
}

double yawAtEnd(const Trajectory& trajectory) { return trajectory.yaw->evaluate(trajectory.yaw->duration())[0]; }

}  // namespace

TEST(TrackingPlanner, ParsesModes) {
  EXPECT_EQ(parseViewMode("side"), ViewMode::kSide);
  EXPECT_FALSE(parseViewMode("sideways"));
  EXPECT_STREQ(toString(ViewMode::kBack), "back");
}

TEST(TrackingPlanner, FixedViewModesHoldTheirAngleFromTheHeading) {
  const MapSnapshot map = makeMap();
  SubjectState subject;
  subject.heading = 0.5;  // facing 28.6 deg
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(4.0, 1.0, 1.5);
  for (auto [mode, angle] : {std::pair{ViewMode::kFront, 0.0}, {ViewMode::kSide, 0.5 * M_PI}, {ViewMode::kBack, M_PI}}) {
    TrackingPlannerConfig config;
    config.mode = mode;
    TrackingPlanner planner(config);
    const TrackingPlan plan = planner.plan(10.0, vehicle, subject, nullptr, map);
    ASSERT_TRUE(plan.ok()) << toString(mode) << ": " << toString(plan.path.status) << " " << plan.goal_reason;
    ASSERT_TRUE(plan.goal);
    const Eigen::Vector3d end = plan.trajectory->position.evaluate(plan.trajectory->position.duration());
    const double view_yaw = std::atan2(end.y(), end.x());
    EXPECT_NEAR(std::remainder(view_yaw - (subject.heading + angle), 2 * M_PI), 0.0, 0.1) << toString(mode);
    EXPECT_NEAR(end.head<2>().norm(), config.viewpoints.preferred_distance * std::cos(config.baseline_elevation), 0.3);
    // At the end the drone looks at the subject.
    EXPECT_NEAR(std::remainder(yawAtEnd(*plan.trajectory) - (view_yaw + M_PI), 2 * M_PI), 0.0, 0.1) << toString(mode);
    EXPECT_EQ(plan.trajectory->start_time, 10.0);
  }
}

TEST(TrackingPlanner, ActiveModeFliesToTheBestViewOfTheField) {
  const MapSnapshot map = makeMap();
  TrackingPlanner planner;
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(4.0, 0.0, 1.5);  // where the image was taken (bearing 0)
  const FieldObservation field = goodAtPlus90(10.0);
  const TrackingPlan plan = planner.plan(10.1, vehicle, SubjectState{}, &field, map);
  ASSERT_TRUE(plan.ok()) << plan.goal_reason;
  ASSERT_TRUE(plan.decision && plan.decision->chosen);
  const Eigen::Vector3d goal = *plan.goal;
  EXPECT_NEAR(std::atan2(goal.y(), goal.x()), 0.5 * M_PI, 1e-6);
  EXPECT_FALSE(planner.pesdf().empty());
  // The pitch points the camera down at the torso from above it.
  const double pitch = plan.trajectory->pitch->evaluate(plan.trajectory->pitch->duration())[0];
  EXPECT_GT(pitch, 0.0);
}

TEST(TrackingPlanner, AnOldFieldFallsBackToTheDefaultView) {
  const MapSnapshot map = makeMap();
  TrackingPlannerConfig config;
  config.field_hold_time = 1.0;
  TrackingPlanner planner(config);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(4.0, 0.0, 1.5);
  const FieldObservation field = goodAtPlus90(10.0);
  const TrackingPlan plan = planner.plan(12.0, vehicle, SubjectState{}, &field, map);
  ASSERT_TRUE(plan.ok());
  EXPECT_FALSE(plan.decision);
  EXPECT_NE(plan.goal_reason.find("too old"), std::string::npos);
  EXPECT_NEAR(std::atan2(plan.goal->y(), plan.goal->x()), 0.0, 1e-6);  // front (heading 0)
}

TEST(TrackingPlanner, JposeGuidesThePathThroughBetterViewsWithoutLosingClearance) {
  const MapSnapshot map = makeMap();
  const FieldObservation observation = goodAtPlus90(0.0);
  const PerceptionField field(24, kElevations, observation.errors, Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  PEsdf pesdf;
  pesdf.rebuild(map.esdf, field);
  const PoseCost pose_cost(pesdf);

  TrajectoryPlannerConfig config;
  config.optimizer.field_weight = 5.0;
  TrajectoryPlanner planner(config);
  PlanningProblem problem;
  problem.start_position = Eigen::Vector3d(4.0, -1.0, 1.5);
  problem.goal_position = Eigen::Vector3d(-4.0, 1.0, 1.5);  // across to the far side, past poor and good views
  const EsdfDistanceField distance(map.esdf);
  const PlanResult without = planner.plan(map.grid, distance, problem, nullptr);
  const PlanResult with = planner.plan(map.grid, distance, problem, &pose_cost);
  ASSERT_TRUE(without.ok()) << toString(without.status) << " " << toString(without.optimization_status);
  ASSERT_TRUE(with.ok()) << toString(with.status) << " " << toString(with.optimization_status);

  auto mean_error = [&](const UniformBspline& spline) {
    double sum = 0.0;
    int n = 0;
    for (double t = 0.0; t <= spline.duration(); t += 0.05, ++n) sum += field.error(spline.evaluate(t));
    return sum / n;
  };
  EXPECT_LT(mean_error(*with.trajectory), mean_error(*without.trajectory) - 0.02);
  EXPECT_GE(with.min_clearance, config.optimizer.min_clearance);
}

// Closed loop without a vehicle model: replanning at 15 Hz from the executing trajectory, which
// the vehicle follows exactly, while the subject walks at 1.2 m/s. The fixed view must keep up.
TEST(TrackingPlanner, KeepsUpWithAWalkingSubjectInSideMode) {
  const MapSnapshot map = test::unknownMap(Eigen::Vector3d(40.0, 14.0, 4.0), Eigen::Vector3d(10.0, 0.0, 1.8));

  TrackingPlannerConfig config;
  config.mode = ViewMode::kSide;
  config.trajectory.max_velocity = 2.5;
  config.prediction_time = 0.5;  // leads the view by 0.6 m at 1.2 m/s: 8 deg at 4 m
  TrackingPlanner planner(config);
  SubjectState subject;
  subject.velocity = Eigen::Vector3d(1.2, 0.0, 0.0);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(0.0, 4.0, 2.0);
  std::optional<Trajectory> executing;
  const double dt = 1.0 / 15.0;
  double worst_late_error = 0.0;
  for (int k = 0; k < 150; ++k) {
    const double time = k * dt;
    subject.position = Eigen::Vector3d(1.2 * time, 0.0, 0.0);
    subject.stamp = time;
    if (executing) {
      const double t = time - executing->start_time;
      vehicle.position = executing->position.evaluate(t);
      vehicle.velocity = executing->position.evaluateDerivative(t, 1);
    }
    const TrackingPlan plan = planner.plan(time, vehicle, subject, nullptr, map);
    ASSERT_TRUE(plan.ok()) << "at " << time << ": " << toString(plan.path.status);
    executing = plan.trajectory;
    if (time > 6.0) {
      const Eigen::Vector3d offset = vehicle.position - subject.position;
      const double view_error = std::remainder(std::atan2(offset.y(), offset.x()) - 0.5 * M_PI, 2 * M_PI);
      worst_late_error = std::max(worst_late_error, std::abs(view_error));
    }
  }
  EXPECT_LT(worst_late_error, 15.0 * M_PI / 180.0);
}

// Nearest horizontal approach of the trajectory to a standing subject at the origin.
double closestApproach(const Trajectory& trajectory) {
  double closest = 1e9;
  for (double t = 0.0; t <= trajectory.position.duration(); t += 0.02)
    closest = std::min(closest, trajectory.position.evaluate(t).head<2>().norm());
  return closest;
}

TEST(TrackingPlanner, FliesAroundTheSubjectNotThroughIt) {
  // From close in front to the back view: the straight line crosses the subject, who is not in the
  // map (the camera has not seen them yet). The keep-out bends the path around them.
  const MapSnapshot map = makeMap();
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(2.5, 0.3, 1.5);
  TrackingPlannerConfig config;
  config.mode = ViewMode::kBack;
  config.subject_keep_out = 0.0;
  TrackingPlanner without(config);
  const TrackingPlan straight = without.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(straight.ok()) << toString(straight.path.status);
  config.subject_keep_out = 2.0;
  TrackingPlanner with(config);
  const TrackingPlan around = with.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(around.ok()) << toString(around.path.status);
  EXPECT_LT(closestApproach(*straight.trajectory), 1.0);
  // The front end routes around the keep-out; the optimizer's soft term holds the curve near it.
  EXPECT_GT(closestApproach(*around.trajectory), 1.85);
}

// The share of a trajectory's time from which the map hides a standing subject at the origin.
double hiddenShare(const Trajectory& trajectory, const MapSnapshot& map) {
  const EsdfDistanceField distance(map.esdf);
  const SubjectVisibility visibility(distance, Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d::Zero(), 0.0);
  int hidden = 0, samples = 0;
  for (double t = 0.0; t <= trajectory.position.duration(); t += 0.02, ++samples)
    hidden += visibility.lineClearance(t, trajectory.position.evaluate(t)) < 0.0;
  return static_cast<double>(hidden) / samples;
}

// A 14 x 14 x 4 m window around the subject at the origin with one trunk of 0.6 m at (x, y).
MapSnapshot mapWithTrunkAt(double x, double y) {
  MapSnapshot map = test::unknownMap(Eigen::Vector3d(14.0, 14.0, 4.0), Eigen::Vector3d(0.0, 0.0, 1.8));
  for (double z = 0.1; z < 3.6; z += 0.2)
    for (double dx = -0.2; dx <= 0.2; dx += 0.2)
      for (double dy = -0.2; dy <= 0.2; dy += 0.2) map.grid.setOccupied(Eigen::Vector3d(x + dx, y + dy, z));
  map.esdf.update(map.grid);
  return map;
}

TEST(TrackingPlanner, KeepsTheSubjectInSightOnTheWayToTheView) {
  // From the subject's left to the front view: a trunk between the subject and the straight way
  // there hides them from part of it, in every mode; the line-of-sight term bends the way.
  const MapSnapshot map = mapWithTrunkAt(0.5, 2.0);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(0.0, 4.0, 2.0);
  TrackingPlannerConfig config;
  config.mode = ViewMode::kFront;
  TrackingPlanner watching(config);
  config.trajectory.optimizer.visibility_weight = 0.0;
  TrackingPlanner blind(config);
  const TrackingPlan straight = blind.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(straight.ok()) << toString(straight.path.status);
  const TrackingPlan bent = watching.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(bent.ok()) << toString(bent.path.status);
  EXPECT_GT(hiddenShare(*straight.trajectory, map), 0.08);
  EXPECT_LT(hiddenShare(*bent.trajectory, map), 0.6 * hiddenShare(*straight.trajectory, map));
  EXPECT_GE(bent.path.min_clearance, config.trajectory.optimizer.min_clearance);
}

TEST(TrackingPlanner, WhereTheLineOfSightCannotBeKeptSafelyTheWayIsPlannedWithoutIt) {
  // The trunk stands beside the straight way, and the view past it lies on its other side: the
  // line-of-sight term alone pulls the curve into the trunk. The plan is the one without it.
  const MapSnapshot map = mapWithTrunkAt(1.5, 1.5);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(0.0, 4.0, 2.0);
  TrackingPlannerConfig config;
  config.mode = ViewMode::kFront;
  TrackingPlanner watching(config);
  config.trajectory.optimizer.visibility_weight = 0.0;
  TrackingPlanner blind(config);
  const TrackingPlan plan = watching.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(plan.ok()) << toString(plan.path.status);
  const TrackingPlan without = blind.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(without.ok());
  EXPECT_TRUE(plan.trajectory->position.controlPoints().isApprox(without.trajectory->position.controlPoints()));
  EXPECT_GE(plan.path.min_clearance, config.trajectory.optimizer.min_clearance);
}

TEST(TrackingPlanner, TheKeepOutMustLieInsideTheViewingBand) {
  TrackingPlannerConfig config;
  config.subject_keep_out = config.field.min_distance;
  EXPECT_THROW(TrackingPlanner{config}, std::invalid_argument);
  config.subject_keep_out = -0.1;
  EXPECT_THROW(TrackingPlanner{config}, std::invalid_argument);
}

TEST(TrackingPlanner, ASubjectBeyondTheLocalMapIsApproached) {
  const MapSnapshot map = makeMap();  // 14 x 14 m around the origin
  TrackingPlanner planner;            // active mode without a field: the default (front) view
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(0.0, 0.0, 1.5);
  SubjectState subject;
  subject.position = Eigen::Vector3d(16.0, 2.0, 0.0);  // walked away, out of the window
  const TrackingPlan plan = planner.plan(0.0, vehicle, subject, nullptr, map);
  ASSERT_TRUE(plan.ok()) << plan.goal_reason << " " << toString(plan.path.status);
  const Eigen::Vector3d end = plan.trajectory->position.evaluate(plan.trajectory->position.duration());
  EXPECT_TRUE(map.grid.inWindow(end));
  EXPECT_LT((end - subject.position).norm(), (vehicle.position - subject.position).norm() - 4.0);
  EXPECT_NE(plan.goal_reason.find("beyond the local map"), std::string::npos);
}

TEST(TrackingPlanner, AViewBeyondTheLocalMapOnTheFarSideOfTheSubjectIsApproachedRoundThem) {
  // The drone 5 m behind the subject (heading +x), its 14 m window centred on it: the front view,
  // 4 m ahead of the subject, is beyond the window, and the straight line to it runs through the
  // subject and their keep-out. The drone goes round them instead, a step at a time.
  const MapSnapshot map = test::unknownMap(Eigen::Vector3d(14.0, 14.0, 4.0), Eigen::Vector3d(-5.0, 0.0, 1.8));
  TrackingPlannerConfig config;
  config.mode = ViewMode::kFront;
  TrackingPlanner planner(config);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(-5.0, 0.0, 1.5);
  const TrackingPlan plan = planner.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(plan.ok()) << plan.goal_reason << " " << toString(plan.path.status) << " "
                         << toString(plan.path.front_end_status);
  EXPECT_NE(plan.goal_reason.find("beyond the local map"), std::string::npos);
  const Eigen::Vector3d end = plan.trajectory->position.evaluate(plan.trajectory->position.duration());
  EXPECT_GT(std::abs(end.y()), 2.5) << end.transpose();          // to one side of the subject
  EXPECT_GT(end.head<2>().norm(), config.subject_keep_out) << end.transpose();
  EXPECT_GT(closestApproach(*plan.trajectory), 1.85);
}

TEST(TrackingPlanner, WithObservedSpaceAViewTheCameraHasNotSeenIsApproached) {
  // The best views (azimuth 90 deg, at the preferred distance) lie in space the camera has not seen:
  // chosen all the same, and flown towards as far as the trajectory can stop before that space.
  TrackingPlannerConfig config;
  config.trajectory.observed_space.enabled = true;
  const double distance = config.viewpoints.preferred_distance;
  const MapSnapshot map = makeObservedMap(Eigen::Vector3d(0.0, distance, 1.5), 2.0);
  TrackingPlanner planner(config);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(4.0, 0.0, 1.5);
  const FieldObservation field = goodAtPlus90(10.0);
  const TrackingPlan plan = planner.plan(10.1, vehicle, SubjectState{}, &field, map);
  ASSERT_TRUE(plan.decision && plan.decision->chosen) << plan.goal_reason;
  EXPECT_EQ(plan.decision->rank, 0);
  EXPECT_TRUE(map.grid.isUnknown(plan.decision->chosen->position));
  ASSERT_TRUE(plan.ok()) << toString(plan.path.status);
  ASSERT_TRUE(plan.path.observed_stop.has_value());
  const UniformBspline& position = plan.trajectory->position;
  const Eigen::Vector3d end = position.evaluate(position.duration());
  EXPECT_FALSE(map.grid.isUnknown(end));
  EXPECT_LT((end - plan.decision->chosen->position).norm(), (vehicle.position - plan.decision->chosen->position).norm());
  // The safety check of the executing trajectory accepts it on the map it was planned on.
  EXPECT_TRUE(remainsSafe(*plan.trajectory, 10.1, map, config.trajectory));
}

TEST(TrackingPlanner, TheBodyFacesWhereItFliesAndTheSubjectWhenItStops) {
  // From in front of the subject to the side view: at full speed the body (and its depth camera)
  // faces its velocity, within what heading_speed towards the subject adds; at rest, the subject.
  const MapSnapshot map = makeMap();
  TrackingPlannerConfig config;
  config.mode = ViewMode::kSide;
  TrackingPlanner planner(config);
  VehicleState vehicle;
  vehicle.position = Eigen::Vector3d(4.0, 0.0, 1.5);
  const TrackingPlan plan = planner.plan(0.0, vehicle, SubjectState{}, nullptr, map);
  ASSERT_TRUE(plan.ok()) << plan.goal_reason;
  const Trajectory& trajectory = *plan.trajectory;
  double fastest = 0.0, fastest_time = 0.0;
  for (double t = 0.0; t <= trajectory.position.duration(); t += 0.05) {
    const double speed = trajectory.position.evaluateDerivative(t, 1).head<2>().norm();
    if (speed > fastest) fastest = speed, fastest_time = t;
  }
  ASSERT_GT(fastest, 1.0);
  const Eigen::Vector3d velocity = trajectory.position.evaluateDerivative(fastest_time, 1);
  const double yaw = trajectory.yaw->evaluate(fastest_time)[0];
  EXPECT_LT(std::abs(std::remainder(yaw - std::atan2(velocity.y(), velocity.x()), 2 * M_PI)),
            std::asin(config.heading_speed / fastest) + 0.1);
  const Eigen::Vector3d end = trajectory.position.evaluate(trajectory.position.duration());
  EXPECT_NEAR(std::remainder(yawAtEnd(trajectory) - std::atan2(-end.y(), -end.x()), 2 * M_PI), 0.0, 0.1);
}

TEST(TrackingPlanner, WithObservedSpaceAnUnseenViewJustAboveTheDroneIsApproachedNotRefused) {
  // The chosen view (+y, 20 deg up) is 0.9 m above the drone, in space the camera has not seen: the
  // front end, which keeps to observed space near the start, would refuse it as a goal; the plan
  // ends at the last observed point below it instead.
  TrackingPlannerConfig config;
  config.trajectory.observed_space.enabled = true;
  const double distance = config.viewpoints.preferred_distance, elevation = 20.0 * M_PI / 180.0;
  const Eigen::Vector3d view(0.0, distance * std::cos(elevation), 1.0 + distance * std::sin(elevation));
  const MapSnapshot map = makeObservedMap(view, 0.5);
  TrackingPlanner planner(config);
  VehicleState vehicle;
  vehicle.position = view - Eigen::Vector3d(0.0, 0.0, 0.9);
  const FieldObservation field = goodAtPlus90(10.0);
  const TrackingPlan plan = planner.plan(10.1, vehicle, SubjectState{}, &field, map);
  ASSERT_TRUE(plan.decision && plan.decision->chosen) << plan.goal_reason;
  EXPECT_LT((plan.decision->chosen->position - view).norm(), 1e-6);
  ASSERT_TRUE(plan.ok()) << toString(plan.path.status) << " / " << toString(plan.path.front_end_status);
  const UniformBspline& position = plan.trajectory->position;
  const Eigen::Vector3d end = position.evaluate(position.duration());
  EXPECT_FALSE(map.grid.isUnknown(end));
  EXPECT_LT((end - view).norm(), 0.9 + 1e-6);
}
