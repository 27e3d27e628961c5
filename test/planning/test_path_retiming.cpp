#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "active_hpe/planning/path_retiming.h"

using namespace active_hpe::planning;

namespace {

// A spline through samples at `interval` with the given end velocities (zero accelerations).
UniformBspline splineThrough(const Eigen::MatrixXd& samples, double interval, const Eigen::Vector3d& start_velocity,
                             const Eigen::Vector3d& end_velocity) {
  return UniformBspline::fit(samples, interval, start_velocity, Eigen::Vector3d::Zero(), end_velocity,
                             Eigen::Vector3d::Zero());
}

// `count` + 1 samples along +x from the origin at height 1.5, x(k) = length * f(k / count).
template <typename Shape>
Eigen::MatrixXd lineSamples(double length, int count, Shape shape) {
  Eigen::MatrixXd samples(3, count + 1);
  for (int k = 0; k <= count; ++k) samples.col(k) = Eigen::Vector3d(length * shape(double(k) / count), 0.0, 1.5);
  return samples;
}

struct Extremes {
  double speed = 0.0, acceleration = 0.0, max_x = -1e9, max_offset = 0.0;
};

Extremes extremesOf(const UniformBspline& spline) {
  Extremes e;
  for (double t = 0.0; t <= spline.duration(); t += 0.002) {
    const Eigen::Vector3d p = spline.evaluate(t);
    e.speed = std::max(e.speed, spline.evaluateDerivative(t, 1).norm());
    e.acceleration = std::max(e.acceleration, spline.evaluateDerivative(t, 2).norm());
    e.max_x = std::max(e.max_x, p.x());
    e.max_offset = std::max(e.max_offset, std::hypot(p.y(), p.z() - 1.5));
  }
  return e;
}

RetimingConfig limits(double velocity, double acceleration) {
  RetimingConfig config;
  config.max_velocity = velocity;
  config.max_acceleration = acceleration;
  return config;
}

}  // namespace

TEST(PathRetiming, AStraightRestToRestPathIsFlownNearlyTimeOptimally) {
  // 10 m in 20 s: far slower than the limits need.
  const UniformBspline slow = splineThrough(lineSamples(10.0, 20, [](double u) { return u * u * (3 - 2 * u); }), 1.0,
                                            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const RetimingConfig config = limits(2.0, 3.0);
  const RetimingResult result = retimeAlongPath(slow, config);
  ASSERT_TRUE(result.ok()) << toString(result.status);
  const UniformBspline& fast = *result.trajectory;
  // Trapezoid at 90 % of the limits: 10 / 1.8 + 1.8 / 2.7 = 6.2 s.
  EXPECT_GT(fast.duration(), 6.0);
  EXPECT_LT(fast.duration(), 7.0);
  const Extremes e = extremesOf(fast);
  EXPECT_LE(e.speed, config.max_velocity * 1.001);
  EXPECT_LE(e.acceleration, config.max_acceleration * 1.001);
  EXPECT_GT(e.speed, 0.85 * config.max_velocity);  // it does cruise near the limit
  EXPECT_LT(e.max_offset, 0.01);                    // the same path
  EXPECT_LT((fast.evaluate(0.0) - Eigen::Vector3d(0, 0, 1.5)).norm(), 1e-3);
  EXPECT_LT((fast.evaluate(fast.duration()) - Eigen::Vector3d(10, 0, 1.5)).norm(), 1e-2);
  EXPECT_LT(fast.evaluateDerivative(fast.duration(), 1).norm(), 1e-2);
  EXPECT_NEAR(result.length, 10.0, 0.01);
}

TEST(PathRetiming, APathShorterThanASampleSpacingIsFlownFromRestToRest) {
  // A hop of 0.1 mm to 4 cm (the profile samples every 5 cm), at rest at both ends: the planner's
  // replans while it hovers at its viewpoint. They had been refused as a degenerate profile.
  const RetimingConfig config = limits(2.0, 3.0);
  for (double length : {1e-4, 0.01, 0.04}) {
    const UniformBspline hop = splineThrough(lineSamples(length, 4, [](double u) { return u * u * (3 - 2 * u); }), 0.2,
                                             Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const RetimingResult result = retimeAlongPath(hop, config);
    ASSERT_TRUE(result.ok()) << length << " m: " << toString(result.status);
    const UniformBspline& fast = *result.trajectory;
    // Accelerating half way and braking: 2 sqrt(length / a) at the limit, 0.12 s for 1 cm.
    EXPECT_LT(fast.duration(), 0.5) << length << " m";
    EXPECT_NEAR(fast.evaluate(fast.duration()).x(), length, 1e-3) << length << " m";
    EXPECT_LT(fast.evaluateDerivative(fast.duration(), 1).norm(), 1e-2) << length << " m";
    const Extremes e = extremesOf(fast);
    EXPECT_LE(e.acceleration, config.max_acceleration * 1.001) << length << " m";
    EXPECT_LE(e.max_x, length + 1e-3) << length << " m";
  }
}

TEST(PathRetiming, SlowsOnlyWhereTheLimitIsExceededUnlikeAUniformScale) {
  // The first half at 0.5 m/s, the second at 5 m/s: a uniform slow-down makes the first half crawl.
  const UniformBspline uneven = splineThrough(
      lineSamples(11.0, 20, [](double u) { return u <= 0.5 ? u * (1.0 / 11.0) * 2.0 : (1.0 + (u - 0.5) * 20.0) / 11.0; }),
      0.2, Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(5.0, 0, 0));
  const RetimingConfig config = limits(2.0, 3.0);
  const UniformBspline uniform = uneven.reallocatedForLimits(config.max_velocity, config.max_acceleration);
  const RetimingResult result = retimeAlongPath(uneven, config);
  ASSERT_TRUE(result.ok());
  EXPECT_LT(result.trajectory->duration(), 0.7 * uniform.duration())
      << "per-path " << result.trajectory->duration() << " s, uniform " << uniform.duration() << " s";
  const Extremes e = extremesOf(*result.trajectory);
  EXPECT_LE(e.speed, config.max_velocity * 1.001);
  EXPECT_LE(e.acceleration, config.max_acceleration * 1.001);
}

TEST(PathRetiming, KeepsTheStartStateOfAMovingVehicle) {
  const UniformBspline moving = splineThrough(lineSamples(6.0, 10, [](double u) { return u; }), 0.4,
                                              Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(1.5, 0, 0));
  const RetimingResult result = retimeAlongPath(moving, limits(2.0, 3.0));
  ASSERT_TRUE(result.ok());
  EXPECT_LT((result.trajectory->evaluateDerivative(0.0, 1) - Eigen::Vector3d(1.5, 0, 0)).norm(), 1e-2);
  EXPECT_LT((result.trajectory->evaluateDerivative(result.trajectory->duration(), 1) - Eigen::Vector3d(1.5, 0, 0)).norm(),
            2e-2);
}

TEST(PathRetiming, StopsAtRestAtTheRequestedArcLength) {
  const UniformBspline line = splineThrough(lineSamples(10.0, 20, [](double u) { return u; }), 0.25,
                                            Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d(2.0, 0, 0));
  const RetimingResult result = retimeAlongPath(line, limits(2.0, 3.0), 4.0);
  ASSERT_TRUE(result.ok()) << toString(result.status);
  const UniformBspline& stopping = *result.trajectory;
  const Extremes e = extremesOf(stopping);
  EXPECT_LE(e.max_x, 4.0 + 1e-3);  // never beyond the stop
  EXPECT_GT(stopping.evaluate(stopping.duration()).x(), 3.9);
  EXPECT_LT(stopping.evaluateDerivative(stopping.duration(), 1).norm(), 1e-2);
  EXPECT_LE(e.acceleration, 3.0 * 1.001);
  EXPECT_NEAR(result.length, 4.0, 0.06);
}

TEST(PathRetiming, ReportsAStopThatComesTooSoonForTheStartSpeed) {
  // From 2 m/s, braking at 2.7 m/s^2 takes 0.74 m.
  const UniformBspline line = splineThrough(lineSamples(6.0, 10, [](double u) { return u; }), 0.3,
                                            Eigen::Vector3d(2.0, 0, 0), Eigen::Vector3d(2.0, 0, 0));
  EXPECT_EQ(retimeAlongPath(line, limits(2.0, 3.0), 0.3).status, RetimingStatus::kCannotStop);
  EXPECT_TRUE(retimeAlongPath(line, limits(2.0, 3.0), 1.0).ok());
}

TEST(PathRetiming, AStopAtTheStartHoldsAVehicleAtRest) {
  const UniformBspline line = splineThrough(lineSamples(6.0, 10, [](double u) { return u * u; }), 0.3,
                                            Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0, 0));
  const RetimingResult result = retimeAlongPath(line, limits(2.0, 3.0), 0.0);
  ASSERT_TRUE(result.ok());
  EXPECT_LT(extremesOf(*result.trajectory).max_x, 1e-3);
  EXPECT_LT(extremesOf(*result.trajectory).speed, 1e-3);
}

TEST(PathRetiming, SlowsDownInCurvesToKeepTheAcceleration) {
  // A half circle of radius 1 m from rest to rest, 4 s on the original spline.
  Eigen::MatrixXd samples(3, 21);
  for (int k = 0; k <= 20; ++k) {
    const double angle = M_PI * k / 20;
    samples.col(k) = Eigen::Vector3d(std::sin(angle), 1.0 - std::cos(angle), 1.5);
  }
  const UniformBspline arc = splineThrough(samples, 0.2, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const RetimingConfig config = limits(3.0, 3.0);
  const RetimingResult result = retimeAlongPath(arc, config);
  ASSERT_TRUE(result.ok());
  const Extremes e = extremesOf(*result.trajectory);
  EXPECT_LE(e.acceleration, config.max_acceleration * 1.001);
  EXPECT_LE(e.speed, std::sqrt(config.max_acceleration * 1.0));  // v^2 / r <= a on the 1 m radius
  // Near time-optimal: 0.8 of 90 % of the acceleration for turning gives 1.47 m/s; with speeding up
  // and braking on what is left, about 3 s.
  EXPECT_GT(result.trajectory->duration(), 2.5);
  EXPECT_LT(result.trajectory->duration(), 3.6);
}

TEST(PathRetiming, ATurnBackOnTheSpotIsFlownThroughARestNotForever) {
  // Out along x and back: the original spline slows to nearly nothing at the turn, where its own
  // derivatives give no usable curvature.
  Eigen::MatrixXd samples(3, 9);
  const double xs[] = {0.0, 0.5, 1.0, 1.5, 2.0, 1.5, 1.0, 0.5, 0.0};
  for (int k = 0; k < 9; ++k) samples.col(k) = Eigen::Vector3d(xs[k], 0.0, 1.5);
  const UniformBspline there_and_back = splineThrough(samples, 0.5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const RetimingConfig config = limits(2.0, 3.0);
  const RetimingResult result = retimeAlongPath(there_and_back, config);
  ASSERT_TRUE(result.ok());
  EXPECT_LT(result.trajectory->duration(), 8.0);
  const Extremes e = extremesOf(*result.trajectory);
  EXPECT_LE(e.acceleration, config.max_acceleration * 1.001);
  EXPECT_LE(e.speed, config.max_velocity * 1.001);
  EXPECT_NEAR(e.max_x, extremesOf(there_and_back).max_x, 0.05);  // still turns where the path does
}

TEST(PathRetiming, AProfileLongerThanTheFitsBoundIsRefusedNotFitted) {
  // 10 m rest to rest takes 6.2 s (above): 32 knot spans of 0.2 s. The fit is cubic in the spans, so
  // a profile beyond max_intervals is refused rather than solved for seconds.
  const UniformBspline line = splineThrough(lineSamples(10.0, 20, [](double u) { return u * u * (3 - 2 * u); }), 1.0,
                                            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  RetimingConfig config = limits(2.0, 3.0);
  const RetimingResult fitted = retimeAlongPath(line, config);
  ASSERT_TRUE(fitted.ok());
  EXPECT_LE(fitted.trajectory->numControlPoints(), config.max_intervals + 3);
  config.max_intervals = 20;  // 4 s
  EXPECT_EQ(retimeAlongPath(line, config).status, RetimingStatus::kInvalidInput);
  // At 0.1 m/s the same path takes 110 s: 550 spans, more than the default allows (a 40 ms fit, and
  // at 2000 spans 2 s).
  EXPECT_EQ(retimeAlongPath(line, limits(0.1, 3.0)).status, RetimingStatus::kInvalidInput);
}

TEST(PathRetiming, ValidatesItsConfigAndInput) {
  RetimingConfig bad;
  bad.limit_margin = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = RetimingConfig();
  bad.normal_acceleration_share = 1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = RetimingConfig();
  bad.max_intervals = 3;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  const UniformBspline flat(Eigen::MatrixXd::Zero(2, 6), 3, 0.1);
  EXPECT_EQ(retimeAlongPath(flat, RetimingConfig()).status, RetimingStatus::kInvalidInput);
}

// Replanning starts each trajectory from the state the vehicle is in: the re-timed trajectory must
// start at that velocity. A uniform slow-down of the fit (when its convex-hull bound exceeds a limit)
// scaled the start velocity too: 54 % of the replans of a dense-forest run started >3 % slower than
// the trajectory they replaced (up to 0.9 m/s of velocity step), and those steps were the vehicle's
// largest tracking errors.
TEST(PathRetiming, KeepsTheStartVelocityOfTheVehicle) {
  const RetimingConfig config = limits(2.5, 3.0);
  // Bends the start speed can enter within the limits (a sharper one right ahead of a fast vehicle
  // can only be flown slower from the start: the uniform slow-down remains the last resort).
  for (const double start_speed : {1.0, 1.5, 2.0}) {
    for (const double bend : {0.0, 0.5, 1.0}) {
      // Moving along +x at start_speed (the samples' pace), then a bend of `bend` m sideways over 4 m.
      Eigen::MatrixXd samples(3, 21);
      for (int k = 0; k <= 20; ++k) {
        const double u = k / 20.0;
        samples.col(k) = Eigen::Vector3d(4.0 * u, bend * u * u * (3 - 2 * u), 1.5);
      }
      const Eigen::Vector3d start_velocity(start_speed, 0.0, 0.0);
      const UniformBspline path = splineThrough(samples, 0.2 / start_speed, start_velocity, start_velocity);
      const RetimingResult result = retimeAlongPath(path, config);
      ASSERT_TRUE(result.ok()) << toString(result.status);
      const Eigen::Vector3d flown_start = result.trajectory->evaluateDerivative(0.0, 1);
      EXPECT_LT((flown_start - path.evaluateDerivative(0.0, 1)).norm(), 0.01 * start_speed)
          << "start speed " << start_speed << ", bend " << bend << ": starts at " << flown_start.transpose();
      const Extremes e = extremesOf(*result.trajectory);
      EXPECT_LE(e.speed, config.max_velocity * 1.001);
      EXPECT_LE(e.acceleration, config.max_acceleration * 1.001);
    }
  }
}
