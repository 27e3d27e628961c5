#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "active_hpe/planning/uniform_bspline.h"

using active_hpe::planning::UniformBspline;

namespace {

Eigen::MatrixXd randomPoints(int dim, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  Eigen::MatrixXd points(dim, count);
  for (int c = 0; c < count; ++c)
    for (int r = 0; r < dim; ++r) points(r, c) = uniform(rng);
  return points;
}

}  // namespace

TEST(UniformBspline, DurationKnotsAndAccessors) {
  const UniformBspline spline(randomPoints(3, 10, 1), 3, 0.5);
  EXPECT_DOUBLE_EQ(spline.duration(), (10 - 3) * 0.5);
  const Eigen::VectorXd knots = spline.knots();
  ASSERT_EQ(knots.size(), 10 + 3 + 1);  // n + p + 2 with n + 1 = 10
  EXPECT_DOUBLE_EQ(knots[3], 0.0);
  EXPECT_DOUBLE_EQ(knots[0], -1.5);
  EXPECT_DOUBLE_EQ(knots[13], 5.0);
  EXPECT_EQ(spline.degree(), 3);
  EXPECT_DOUBLE_EQ(spline.knotSpan(), 0.5);
}

TEST(UniformBspline, CubicMatchesClosedFormAtKnots) {
  // A uniform cubic at a knot is (P0 + 4 P1 + P2) / 6; its velocity (P2 - P0) / (2 dt).
  const Eigen::MatrixXd points = randomPoints(2, 6, 2);
  const double dt = 0.3;
  const UniformBspline spline(points, 3, dt);
  for (int k = 0; k <= 3; ++k) {
    const Eigen::VectorXd expected = (points.col(k) + 4 * points.col(k + 1) + points.col(k + 2)) / 6.0;
    EXPECT_LT((spline.evaluate(k * dt) - expected).norm(), 1e-12) << "knot " << k;
    const Eigen::VectorXd velocity = (points.col(k + 2) - points.col(k)) / (2 * dt);
    EXPECT_LT((spline.evaluateDerivative(k * dt, 1) - velocity).norm(), 1e-12) << "knot " << k;
  }
}

TEST(UniformBspline, ConstantAndLinearPrecision) {
  // B-splines reproduce polynomials up to their degree: equally spaced collinear points give a
  // straight line traversed at constant speed.
  const int degree = 4;
  Eigen::MatrixXd points(1, 9);
  for (int i = 0; i < 9; ++i) points(0, i) = 2.0 * i;
  const UniformBspline spline(points, degree, 0.5);
  for (double t = 0.0; t <= spline.duration(); t += 0.07) {
    EXPECT_NEAR(spline.evaluateDerivative(t, 1)[0], 4.0, 1e-10);
    EXPECT_NEAR(spline.evaluateDerivative(t, 2)[0], 0.0, 1e-9);
  }
}

TEST(UniformBspline, PartitionOfUnity) {
  for (int degree = 0; degree <= 7; ++degree) {
    double weights[UniformBspline::kMaxDegree + 1];
    for (double s = 0.0; s <= 1.0; s += 0.125) {
      UniformBspline::basisWeights(degree, s, 0, 1.0, weights);
      double sum = 0.0;
      for (int r = 0; r <= degree; ++r) {
        EXPECT_GE(weights[r], -1e-15);
        sum += weights[r];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12) << "degree " << degree << " s " << s;
    }
  }
}

class DerivativeVsFiniteDifference : public ::testing::TestWithParam<int> {};

TEST_P(DerivativeVsFiniteDifference, DerivativeSplinesMatchCentralDifferences) {
  const int degree = GetParam();
  const UniformBspline spline(randomPoints(3, degree + 6, 10 + degree), degree, 0.4);
  const UniformBspline velocity = spline.derivative();
  ASSERT_EQ(velocity.degree(), degree - 1);
  EXPECT_NEAR(velocity.duration(), spline.duration(), 1e-12);
  const double h = 1e-6;
  // Inside spans (away from knots, where a low-degree derivative may jump).
  for (double t = 0.05; t < spline.duration() - 0.05; t += 0.13) {
    if (std::fabs(std::remainder(t, 0.4)) < 2 * h) continue;
    const Eigen::VectorXd fd = (spline.evaluate(t + h) - spline.evaluate(t - h)) / (2 * h);
    EXPECT_LT((velocity.evaluate(t) - fd).norm(), 1e-6 * (1 + fd.norm())) << "t " << t;
    EXPECT_LT((spline.evaluateDerivative(t, 1) - velocity.evaluate(t)).norm(), 1e-9);
    if (degree >= 2) {
      const UniformBspline acceleration = velocity.derivative();
      const Eigen::VectorXd fd2 = (velocity.evaluate(t + h) - velocity.evaluate(t - h)) / (2 * h);
      EXPECT_LT((acceleration.evaluate(t) - fd2).norm(), 1e-5 * (1 + fd2.norm())) << "t " << t;
      EXPECT_LT((spline.evaluateDerivative(t, 2) - acceleration.evaluate(t)).norm(), 1e-8);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Degrees, DerivativeVsFiniteDifference, ::testing::Values(1, 2, 3, 4, 5, 7));

TEST(UniformBspline, DerivativeOfDegreeZeroThrows) {
  const UniformBspline spline(randomPoints(1, 3, 3), 0, 1.0);
  EXPECT_THROW(spline.derivative(), std::logic_error);
}

TEST(UniformBspline, EvaluationClampsOutsideTheDomain) {
  const UniformBspline spline(randomPoints(3, 7, 4), 3, 0.2);
  EXPECT_LT((spline.evaluate(-1.0) - spline.evaluate(0.0)).norm(), 1e-15);
  EXPECT_LT((spline.evaluate(99.0) - spline.evaluate(spline.duration())).norm(), 1e-15);
  Eigen::Vector3d buffer;
  spline.evaluateInto(0.37, 1, buffer);
  EXPECT_LT((buffer - spline.evaluateDerivative(0.37, 1)).norm(), 1e-15);
  Eigen::Vector2d wrong_size;
  EXPECT_THROW(spline.evaluateInto(0.37, 0, wrong_size), std::invalid_argument);
}

TEST(UniformBspline, RejectsBadConstruction) {
  EXPECT_THROW(UniformBspline(randomPoints(3, 3, 5), 3, 0.1), std::invalid_argument);   // too few points
  EXPECT_THROW(UniformBspline(randomPoints(3, 8, 5), 3, 0.0), std::invalid_argument);   // zero span
  EXPECT_THROW(UniformBspline(randomPoints(3, 8, 5), -1, 0.1), std::invalid_argument);  // bad degree
}

TEST(UniformBspline, RejectsDenormalAndOverflowingKnotSpans) {
  const Eigen::MatrixXd points = randomPoints(3, 8, 5);
  const double denormal = std::numeric_limits<double>::denorm_min();
  EXPECT_THROW(UniformBspline(points, 3, denormal), std::invalid_argument);
  EXPECT_THROW(UniformBspline(points, 3, std::numeric_limits<double>::min() / 4), std::invalid_argument);
  EXPECT_THROW(UniformBspline(points, 3, std::nan("")), std::invalid_argument);
  // 5 spans of 1e308 s: a finite span whose duration overflows.
  EXPECT_THROW(UniformBspline(points, 3, 1e308), std::invalid_argument);
  const Eigen::MatrixXd samples = randomPoints(3, 5, 6);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_THROW(UniformBspline::fit(samples, denormal, zero, zero, zero, zero), std::invalid_argument);
  // The smallest normal span is still a spline, with finite values at its ends.
  const UniformBspline tiny(points, 3, std::numeric_limits<double>::min());
  EXPECT_TRUE(tiny.evaluate(1.0).allFinite());
  EXPECT_LT((tiny.evaluate(1.0) - (points.col(5) + 4 * points.col(6) + points.col(7)) / 6.0).norm(), 1e-12);
}

TEST(UniformBspline, NanTimeThrowsAndInfiniteTimesClamp) {
  const UniformBspline spline(randomPoints(3, 7, 4), 3, 0.2);
  const double nan = std::nan("");
  EXPECT_THROW(spline.evaluate(nan), std::invalid_argument);
  EXPECT_THROW(spline.evaluateDerivative(nan, 2), std::invalid_argument);
  Eigen::Vector3d buffer;
  EXPECT_THROW(spline.evaluateInto(nan, 1, buffer), std::invalid_argument);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_LT((spline.evaluate(-inf) - spline.evaluate(0.0)).norm(), 1e-15);
  EXPECT_LT((spline.evaluate(inf) - spline.evaluate(spline.duration())).norm(), 1e-15);
  EXPECT_LT((spline.evaluateDerivative(inf, 1) - spline.evaluateDerivative(spline.duration(), 1)).norm(), 1e-12);
}

class FitRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(FitRoundTrip, SamplesOfASplineAreFittedBackExactly) {
  // Sampling a spline at its knots and fitting with its true end derivatives recovers it: the
  // conditions are consistent, so the least-squares solution interpolates them exactly.
  const int degree = GetParam();
  const double dt = 0.25;
  const UniformBspline original(randomPoints(3, 14, 20 + degree), degree, dt);
  const int last = static_cast<int>(std::lround(original.duration() / dt));
  Eigen::MatrixXd samples(3, last + 1);
  for (int k = 0; k <= last; ++k) samples.col(k) = original.evaluate(k * dt);
  const double end = original.duration();
  const UniformBspline fitted = UniformBspline::fit(
      samples, dt, original.evaluateDerivative(0, 1), original.evaluateDerivative(0, 2),
      original.evaluateDerivative(end, 1), original.evaluateDerivative(end, 2), degree);
  EXPECT_NEAR(fitted.duration(), end, 1e-12);
  for (int k = 0; k <= last; ++k) EXPECT_LT((fitted.evaluate(k * dt) - samples.col(k)).norm(), 1e-9);
  EXPECT_LT((fitted.evaluateDerivative(0, 1) - original.evaluateDerivative(0, 1)).norm(), 1e-8);
  EXPECT_LT((fitted.evaluateDerivative(end, 1) - original.evaluateDerivative(end, 1)).norm(), 1e-8);
  if (degree == 3) {
    // A cubic is fully determined by these conditions: the fit recovers the curve itself.
    for (double t = 0.0; t <= end; t += 0.03) EXPECT_LT((fitted.evaluate(t) - original.evaluate(t)).norm(), 1e-8);
    EXPECT_LT((fitted.evaluateDerivative(end, 2) - original.evaluateDerivative(end, 2)).norm(), 1e-7);
  }
}

INSTANTIATE_TEST_SUITE_P(Degrees, FitRoundTrip, ::testing::Values(3, 4, 5));

TEST(UniformBspline, FitOfAStraightLineAtRestStartsAndEndsAtRest) {
  Eigen::MatrixXd samples(3, 11);
  for (int k = 0; k <= 10; ++k) samples.col(k) = Eigen::Vector3d(0.5 * k, 0.0, 1.0);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
  const UniformBspline fitted = UniformBspline::fit(samples, 0.2, zero, zero, zero, zero);
  EXPECT_LT(fitted.evaluateDerivative(0, 1).norm(), 0.2);
  EXPECT_LT(fitted.evaluateDerivative(fitted.duration(), 1).norm(), 0.2);
  EXPECT_LT((fitted.evaluate(1.0) - Eigen::Vector3d(2.5, 0, 1)).norm(), 0.05);
}

TEST(UniformBspline, FitKeepsTheBoundaryStatesOfAnInconsistentPath) {
  // A zig-zag that no cubic interpolates: the residual must go to the interior, not to the ends.
  Eigen::MatrixXd samples(3, 9);
  for (int k = 0; k <= 8; ++k) samples.col(k) = Eigen::Vector3d(0.4 * k, (k % 2) * 0.3, 1.0);
  const Eigen::VectorXd start_velocity = Eigen::Vector3d(1.0, 0.5, 0.0), zero = Eigen::VectorXd::Zero(3);
  const UniformBspline fitted = UniformBspline::fit(samples, 0.2, start_velocity, zero, zero, zero);
  EXPECT_LT((fitted.evaluate(0.0) - samples.col(0)).norm(), 1e-3);
  EXPECT_LT((fitted.evaluate(fitted.duration()) - samples.col(8)).norm(), 1e-3);
  EXPECT_LT((fitted.evaluateDerivative(0.0, 1) - start_velocity).norm(), 1e-2);
  EXPECT_LT(fitted.evaluateDerivative(fitted.duration(), 1).norm(), 1e-2);
  EXPECT_LT(fitted.evaluateDerivative(0.0, 2).norm(), 1e-1);
}

TEST(UniformBspline, FitRejectsMismatchedSizes) {
  const Eigen::MatrixXd samples = randomPoints(3, 5, 6);
  const Eigen::VectorXd zero3 = Eigen::VectorXd::Zero(3), zero2 = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(UniformBspline::fit(samples, 0.1, zero2, zero3, zero3, zero3), std::invalid_argument);
  EXPECT_THROW(UniformBspline::fit(samples.leftCols(1), 0.1, zero3, zero3, zero3, zero3), std::invalid_argument);
}

TEST(UniformBspline, ReallocationMakesSampledPathSpeedAndAccelerationFeasible) {
  Eigen::MatrixXd points = randomPoints(3, 12, 7) * 3.0;
  const UniformBspline fast(points, 3, 0.1);
  const double max_velocity = 2.0, max_acceleration = 3.0;
  const double scale = fast.timeScaleForLimits(max_velocity, max_acceleration);
  ASSERT_GT(scale, 1.0);  // the random spline is far too fast
  const UniformBspline slow = fast.reallocatedForLimits(max_velocity, max_acceleration);
  EXPECT_NEAR(slow.knotSpan(), 0.1 * scale, 1e-12);
  double peak_velocity = 0.0, peak_acceleration = 0.0;
  for (double t = 0.0; t <= slow.duration(); t += 0.001) {
    peak_velocity = std::max(peak_velocity, slow.evaluateDerivative(t, 1).norm());
    peak_acceleration = std::max(peak_acceleration, slow.evaluateDerivative(t, 2).norm());
  }
  EXPECT_LE(peak_velocity, max_velocity + 1e-9);
  EXPECT_LE(peak_acceleration, max_acceleration + 1e-9);
  // Tight: one of the two convex-hull bounds is active after scaling.
  const double velocity_bound = slow.maxDerivativeNormBound(1), acceleration_bound = slow.maxDerivativeNormBound(2);
  EXPECT_TRUE(std::fabs(velocity_bound - max_velocity) < 1e-9 || std::fabs(acceleration_bound - max_acceleration) < 1e-9);
  // The geometry is unchanged: same control points.
  EXPECT_EQ((slow.controlPoints() - fast.controlPoints()).norm(), 0.0);
}

TEST(UniformBspline, FeasibleSplineIsNotSlowedDown) {
  Eigen::MatrixXd points(1, 6);
  points << 0, 0.1, 0.2, 0.3, 0.4, 0.5;
  const UniformBspline spline(points, 3, 1.0);
  EXPECT_DOUBLE_EQ(spline.timeScaleForLimits(1.0, 1.0), 1.0);
}
