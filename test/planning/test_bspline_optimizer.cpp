#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "active_hpe/planning/bspline_optimizer.h"
#include "active_hpe/planning/subject_visibility.h"
#include "active_hpe/planning/trajectory_clearance.h"
#include "analytic_fields.h"

using namespace active_hpe::planning;
using active_hpe::planning::test::BowlField;
using active_hpe::planning::test::CylinderField;

namespace {

// A straight cubic from (0, 0, 1) to (length, 0, 1), at rest at both ends (3 equal end points).
UniformBspline straightLine(double length, int interior_points, double knot_span) {
  const int count = interior_points + 6;
  Eigen::MatrixXd q(3, count);
  for (int c = 0; c < count; ++c) {
    const double s = std::clamp(static_cast<double>(c - 2) / (count - 5), 0.0, 1.0);
    q.col(c) = Eigen::Vector3d(length * s, 0.0, 1.0);
  }
  return UniformBspline(q, 3, knot_span);
}

// A J_pose field that is NaN everywhere (a perception field built from NaN keypoints).
class NanField : public FieldCost {
 public:
  double valueAndGradient(const Eigen::Vector3d&, Eigen::Vector3d* gradient) const override {
    gradient->setConstant(std::nan(""));
    return std::nan("");
  }
};

// Runs the optimizer on a spline whose cost is non-finite everywhere and checks the refusal.
void expectNonFiniteCostRefusal(const UniformBspline& initial, const FieldCost* field = nullptr) {
  const CylinderField distance({{{4.0, 0.1}, 0.3}});
  const Eigen::MatrixXd before = initial.controlPoints();
  CostTerms terms;
  terms.field = field;
  const OptimizationResult result = BsplineOptimizer().optimize(initial, distance, terms);
  EXPECT_EQ(result.status, OptimizationStatus::kNonFiniteCost) << result.message;
  EXPECT_FALSE(result.ok());
  EXPECT_FALSE(result.trajectory.has_value());
  EXPECT_EQ(result.iterations, 0);
  EXPECT_NE(result.message.find("not finite"), std::string::npos) << result.message;
  // The input is untouched, NaNs in place (compared bitwise: NaN != NaN).
  ASSERT_EQ(initial.controlPoints().size(), before.size());
  EXPECT_EQ(std::memcmp(initial.controlPoints().data(), before.data(), before.size() * sizeof(double)), 0);
}

}  // namespace

TEST(BsplineOptimizer, RefusesNanFreeControlPoints) {
  Eigen::MatrixXd q = straightLine(8.0, 10, 0.6).controlPoints();
  q(1, 7) = std::nan("");
  expectNonFiniteCostRefusal(UniformBspline(q, 3, 0.6));
}

TEST(BsplineOptimizer, RefusesNanFixedControlPoints) {
  Eigen::MatrixXd q = straightLine(8.0, 10, 0.6).controlPoints();
  q(0, 0) = std::nan("");
  expectNonFiniteCostRefusal(UniformBspline(q, 3, 0.6));
}

TEST(BsplineOptimizer, RefusesControlPointsWhoseCostOverflows) {
  Eigen::MatrixXd q = straightLine(8.0, 10, 0.6).controlPoints();
  q(2, 6) = 1e200;  // its jerk squared overflows
  expectNonFiniteCostRefusal(UniformBspline(q, 3, 0.6));
}

TEST(BsplineOptimizer, RefusesANanField) {
  const NanField field;
  expectNonFiniteCostRefusal(straightLine(8.0, 10, 0.6), &field);
  EXPECT_STREQ(toString(OptimizationStatus::kNonFiniteCost), "non-finite cost");
}

TEST(BsplineOptimizer, TotalCostGradientMatchesFiniteDifferences) {
  BsplineOptimizerConfig config;
  config.fitness_weight = 0.3;
  config.feasibility_weight = 0.5;
  config.max_velocity = 1.0;
  const BsplineOptimizer optimizer(config);
  const CylinderField field({{{3.0, 0.1}, 0.3}, {{3.5, 1.6}, 0.2}});
  const BowlField bowl(Eigen::Vector3d(3.0, 2.0, 1.0));
  // A subject beyond the second trunk, walking: the lines of sight pass it within the margin.
  const SubjectVisibility visibility(field, Eigen::Vector3d(3.0, 4.0, 1.0), Eigen::Vector3d(0.5, 0.0, 0.0), 2.0);
  Eigen::Matrix3Xd q = straightLine(6.0, 8, 0.4).controlPoints();
  q.row(1).array() += 0.05;
  const Eigen::Matrix3Xd reference = straightLine(6.0, 8, 0.4).controlPoints();
  CostTerms terms;
  terms.reference = &reference;
  terms.field = &bowl;
  terms.visibility = &visibility;
  Eigen::Matrix3Xd analytic;
  optimizer.totalCost(q, 0.4, 3, field, terms, 2.0, &analytic);
  {
    Eigen::Matrix3Xd without;
    CostTerms no_visibility = terms;
    no_visibility.visibility = nullptr;
    ASSERT_GT(optimizer.totalCost(q, 0.4, 3, field, terms, 2.0, &without) -
                  optimizer.totalCost(q, 0.4, 3, field, no_visibility, 2.0, &without), 1e-3)
        << "the line-of-sight term must act in this check";
  }
  Eigen::Matrix3Xd scratch;
  const double h = 1e-6;
  for (int c = 3; c < q.cols() - 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      Eigen::Matrix3Xd plus = q, minus = q;
      plus(r, c) += h;
      minus(r, c) -= h;
      const double numeric = (optimizer.totalCost(plus, 0.4, 3, field, terms, 2.0, &scratch) -
                              optimizer.totalCost(minus, 0.4, 3, field, terms, 2.0, &scratch)) /
                             (2 * h);
      EXPECT_NEAR(analytic(r, c), numeric, 1e-5 * (1 + std::fabs(numeric))) << r << "," << c;
    }
  }
}

TEST(BsplineOptimizer, PullsAStraightPathOutOfAnObstacleAndKeepsClearance) {
  // A trunk of radius 0.3 slightly off the straight line: the line passes 0.2 m inside it.
  const CylinderField field({{{4.0, 0.1}, 0.3}});
  const UniformBspline initial = straightLine(8.0, 14, 0.5);
  ASSERT_LT(minimumClearance(initial, field, 0.02), -0.15);
  BsplineOptimizerConfig config;
  config.safety_margin = 0.5;
  config.min_clearance = 0.25;
  const BsplineOptimizer optimizer(config);
  const OptimizationResult result = optimizer.optimize(initial, field);
  ASSERT_TRUE(result.ok()) << toString(result.status) << ": " << result.message;
  const UniformBspline& path = *result.trajectory;
  EXPECT_GE(minimumClearance(path, field, 0.01), 0.25);
  EXPECT_NEAR(result.min_clearance, minimumClearance(path, field, 0.05), 0.02);
  // Ends untouched (they carry the boundary state), and the detour goes the short way round (-y).
  EXPECT_LT((path.evaluate(0.0) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((path.evaluate(path.duration()) - Eigen::Vector3d(8, 0, 1)).norm(), 1e-12);
  EXPECT_LT(path.evaluate(path.duration() / 2)[1], -0.3);
  // Height stays where nothing pushes it.
  for (double t = 0.0; t <= path.duration(); t += 0.1) EXPECT_NEAR(path.evaluate(t)[2], 1.0, 1e-6);
}

TEST(BsplineOptimizer, KeepsAClearPathOnItsLine) {
  // Nothing within the margin: only smoothness acts, which evens out the spacing along the line
  // but has no reason to leave it.
  const CylinderField field({{{4.0, 5.0}, 0.3}});
  const UniformBspline initial = straightLine(8.0, 10, 0.6);
  const OptimizationResult result = BsplineOptimizer().optimize(initial, field);
  ASSERT_TRUE(result.ok()) << result.message;
  const Eigen::MatrixXd& q = result.trajectory->controlPoints();
  EXPECT_LT(q.row(1).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((q.row(2).array() - 1.0).abs().maxCoeff(), 1e-9);
  EXPECT_GT(result.min_clearance, 4.0);
}

TEST(BsplineOptimizer, FieldTermPullsTheMiddleTowardsItsMinimum) {
  const CylinderField nothing({});
  const BowlField bowl(Eigen::Vector3d(4.0, 1.0, 1.0));
  BsplineOptimizerConfig config;
  config.field_weight = 0.05;
  CostTerms terms;
  terms.field = &bowl;
  const OptimizationResult result = BsplineOptimizer(config).optimize(straightLine(8.0, 10, 0.6), nothing, terms);
  ASSERT_TRUE(result.ok()) << result.message;
  // The bowl's minimum is at y = 1; smoothness and the fixed ends hold the curve back near them.
  const UniformBspline& path = *result.trajectory;
  const double middle_y = path.evaluate(path.duration() / 2)[1];
  EXPECT_GT(middle_y, 0.5);
  EXPECT_LT(middle_y, 1.2);
  EXPECT_LT(path.evaluate(0.3)[1], middle_y);
}

TEST(BsplineOptimizer, ReportsCollisionWhenTheFixedEndIsInsideAnObstacle) {
  // The goal itself lies inside a trunk: the fixed end points cannot move, so no optimisation can
  // clear the curve, and the result must say so.
  const CylinderField field({{{8.0, 0.0}, 0.5}});
  const OptimizationResult result = BsplineOptimizer().optimize(straightLine(8.0, 10, 0.6), field);
  EXPECT_EQ(result.status, OptimizationStatus::kInCollision) << result.message;
  EXPECT_FALSE(result.ok());
  EXPECT_LT(result.min_clearance, 0.0);
  EXPECT_EQ(result.rebounds, BsplineOptimizerConfig().max_rebounds);
}

TEST(BsplineOptimizer, ReportsIterationCap) {
  const CylinderField field({{{4.0, 0.1}, 0.3}});
  BsplineOptimizerConfig config;
  config.max_iterations = 1;
  const OptimizationResult result = BsplineOptimizer(config).optimize(straightLine(8.0, 14, 0.5), field);
  EXPECT_EQ(result.status, OptimizationStatus::kNotConverged);
}

TEST(BsplineOptimizer, RejectsTooFewControlPointsAndBadConfig) {
  const CylinderField field({});
  const UniformBspline short_spline(Eigen::MatrixXd::Zero(3, 6), 3, 0.1);
  EXPECT_EQ(BsplineOptimizer().optimize(short_spline, field).status, OptimizationStatus::kInvalidInput);
  BsplineOptimizerConfig config;
  config.safety_margin = 0.0;
  try {
    BsplineOptimizer{config};
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("safety_margin"), std::string::npos);
  }
}
