#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "active_hpe/planning/bspline_optimizer.h"
#include "active_hpe/planning/margin_penalty.h"
#include "active_hpe/planning/subject_visibility.h"
#include "analytic_fields.h"

using namespace active_hpe::planning;
using active_hpe::planning::test::CylinderField;

namespace {

// The cost at p and time t, without the gradient.
double costAt(const SubjectVisibility& visibility, double t, const Eigen::Vector3d& p) {
  Eigen::Vector3d unused;
  return visibility.valueAndGradient(t, p, &unused);
}

}  // namespace

TEST(SubjectVisibility, CostsNothingWhenTheLineOfSightIsClear) {
  const CylinderField field({{{4.0, 3.0}, 0.3}});
  const SubjectVisibility visibility(field, Eigen::Vector3d(0.0, 5.0, 1.0), Eigen::Vector3d::Zero(), 1.0);
  Eigen::Vector3d gradient;
  EXPECT_EQ(visibility.valueAndGradient(0.0, Eigen::Vector3d(0.0, 0.0, 2.0), &gradient), 0.0);
  EXPECT_EQ(gradient, Eigen::Vector3d::Zero());
  EXPECT_NEAR(visibility.lineClearance(0.0, Eigen::Vector3d(0.0, 0.0, 2.0)), 3.7, 0.05);
}

TEST(SubjectVisibility, ATrunkOnTheLineCostsAboutTheIntegralOfThePenalty) {
  // The line x = 0 from y = 0 to the subject at y = 6 passes through a trunk at y = 3.
  const CylinderField field({{{0.0, 3.0}, 0.2}});
  SubjectVisibilityConfig config;
  config.spacing = 0.01;
  const SubjectVisibility visibility(field, Eigen::Vector3d(0.0, 6.0, 1.0), Eigen::Vector3d::Zero(), 1.0, config);
  const Eigen::Vector3d p(0.0, 0.0, 1.0);
  // Along the line the distance is |y - 3| - 0.2, below the margin 0.5 within 0.7 m of y = 3.
  double expected = 0.0, slope;
  for (double y = 0.0005; y < 6.0; y += 0.001) expected += 0.001 * marginPenalty(std::fabs(y - 3.0) - 0.2, 0.5, &slope);
  EXPECT_NEAR(costAt(visibility, 0.0, p), expected, 0.01 * expected);
  EXPECT_NEAR(visibility.lineClearance(0.0, p), -0.2, 0.01);
}

TEST(SubjectVisibility, IgnoresObstaclesNearTheSubject) {
  // The person is in the map: what lies within subject_clearance of the watched point is not checked.
  const CylinderField field({{{0.0, 5.6}, 0.1}});
  const SubjectVisibility visibility(field, Eigen::Vector3d(0.0, 6.0, 1.0), Eigen::Vector3d::Zero(), 1.0);
  EXPECT_NEAR(costAt(visibility, 0.0, Eigen::Vector3d(0.0, 0.0, 1.0)), 0.0, 1e-12);
  // A vehicle closer than subject_clearance + spacing has no line to check.
  EXPECT_EQ(costAt(visibility, 0.0, Eigen::Vector3d(0.0, 5.0, 1.0)), 0.0);
  EXPECT_TRUE(std::isinf(visibility.lineClearance(0.0, Eigen::Vector3d(0.0, 5.0, 1.0))));
}

TEST(SubjectVisibility, WatchesWhereTheSubjectWillBeUpToTheHorizon) {
  const CylinderField field({});
  const SubjectVisibility visibility(field, Eigen::Vector3d(1.0, 2.0, 1.0), Eigen::Vector3d(1.0, 0.5, 0.0), 2.0);
  EXPECT_TRUE(visibility.lookAt(0.0).isApprox(Eigen::Vector3d(1.0, 2.0, 1.0)));
  EXPECT_TRUE(visibility.lookAt(1.0).isApprox(Eigen::Vector3d(2.0, 2.5, 1.0)));
  EXPECT_TRUE(visibility.lookAt(5.0).isApprox(Eigen::Vector3d(3.0, 3.0, 1.0)));  // held beyond the horizon
  // A trunk in the way of where the subject will be, not of where it is.
  const CylinderField trunk({{{3.0, 1.5}, 0.2}});
  const SubjectVisibility walking(trunk, Eigen::Vector3d(0.0, 3.0, 1.0), Eigen::Vector3d(3.0, 0.0, 0.0), 1.0);
  const Eigen::Vector3d p(3.0, -1.0, 1.0);
  EXPECT_EQ(costAt(walking, 0.0, p), 0.0);
  EXPECT_GT(costAt(walking, 1.0, p), 0.05);
}

TEST(SubjectVisibility, GradientMatchesFiniteDifferences) {
  const CylinderField field({{{0.3, 3.0}, 0.25}, {{-0.8, 1.5}, 0.2}});
  const SubjectVisibility visibility(field, Eigen::Vector3d(0.0, 6.0, 1.0), Eigen::Vector3d(0.4, 0.1, 0.0), 1.5);
  for (const auto& [t, p] : {std::pair{0.0, Eigen::Vector3d(0.1, 0.0, 1.5)}, std::pair{0.7, Eigen::Vector3d(-0.5, 0.4, 2.0)},
                             std::pair{2.0, Eigen::Vector3d(0.9, -0.3, 1.2)}, std::pair{0.3, Eigen::Vector3d(0.05, 1.93, 1.1)}}) {
    Eigen::Vector3d gradient;
    const double cost = visibility.valueAndGradient(t, p, &gradient);
    ASSERT_GT(cost, 0.0) << "the check must have something to check at " << p.transpose();
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d h = 1e-6 * Eigen::Vector3d::Unit(a);
      const double numeric = (costAt(visibility, t, p + h) - costAt(visibility, t, p - h)) / 2e-6;
      EXPECT_NEAR(gradient[a], numeric, 1e-4 * (1.0 + std::fabs(numeric))) << "axis " << a << " at " << p.transpose();
    }
  }
}

TEST(SubjectVisibility, CostIsContinuousAsTheLineGrows) {
  // Backing away from the subject adds samples at the vehicle's end of the line: each fades in.
  const CylinderField field({{{0.0, 3.0}, 0.3}});
  const SubjectVisibility visibility(field, Eigen::Vector3d(0.0, 6.0, 1.0), Eigen::Vector3d::Zero(), 1.0);
  double previous = costAt(visibility, 0.0, Eigen::Vector3d(0.0, 0.0, 1.0));
  for (double y = -0.001; y > -0.5; y -= 0.001) {
    const double cost = costAt(visibility, 0.0, Eigen::Vector3d(0.0, y, 1.0));
    EXPECT_NEAR(cost, previous, 2e-3) << "at y = " << y;
    previous = cost;
  }
}

TEST(SubjectVisibility, RejectsBadConfigAndHorizon) {
  const CylinderField field({});
  SubjectVisibilityConfig config;
  config.spacing = 0.0;
  EXPECT_THROW(SubjectVisibility(field, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0, config),
               std::invalid_argument);
  config = {};
  config.margin = std::nan("");
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = {};
  config.subject_clearance = -1.0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  EXPECT_THROW(SubjectVisibility(field, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), -1.0), std::invalid_argument);
}

TEST(SubjectVisibility, TheOptimizerBendsAPathThatATrunkHidesTheSubjectFrom) {
  // A path along y = 0 past a subject at (4, 5); a trunk at (4, 2.5) hides them from the middle of it.
  const CylinderField field({{{4.0, 2.5}, 0.3}});
  const SubjectVisibility visibility(field, Eigen::Vector3d(4.0, 5.0, 1.0), Eigen::Vector3d::Zero(), 0.0);
  const int count = 20;
  Eigen::MatrixXd q(3, count);
  for (int c = 0; c < count; ++c)
    q.col(c) = Eigen::Vector3d(8.0 * std::clamp(static_cast<double>(c - 2) / (count - 5), 0.0, 1.0), 0.0, 1.0);
  const UniformBspline initial(q, 3, 0.4);
  // The share of the curve's time from which the trunk hides the subject.
  auto hiddenShare = [&](const UniformBspline& path) {
    int hidden = 0, samples = 0;
    for (double t = 0.0; t <= path.duration(); t += 0.01, ++samples) hidden += visibility.lineClearance(t, path.evaluate(t)) < 0.0;
    return static_cast<double>(hidden) / samples;
  };
  // The planner's margins (config/planner.yaml).
  BsplineOptimizerConfig config;
  config.safety_margin = 0.7;
  config.min_clearance = 0.4;
  const BsplineOptimizer optimizer(config);
  const OptimizationResult without = optimizer.optimize(initial, field);
  ASSERT_TRUE(without.ok()) << without.message;
  EXPECT_GT(hiddenShare(*without.trajectory), 0.05);
  CostTerms terms;
  terms.visibility = &visibility;
  const OptimizationResult with = optimizer.optimize(initial, field, terms);
  ASSERT_TRUE(with.ok()) << with.message;
  // The curve crosses the trunk's shadow where it is narrow, near the trunk, and keeps its clearance.
  EXPECT_LT(hiddenShare(*with.trajectory), 0.5 * hiddenShare(*without.trajectory));
  EXPECT_GE(with.min_clearance, config.min_clearance);
}
