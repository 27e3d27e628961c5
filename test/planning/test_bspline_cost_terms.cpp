#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "active_hpe/planning/bspline_cost_terms.h"
#include "active_hpe/planning/margin_penalty.h"
#include "analytic_fields.h"

using namespace active_hpe::planning;
using active_hpe::planning::test::BowlField;
using active_hpe::planning::test::CylinderField;

namespace {

using CostFunction = std::function<double(const Eigen::Matrix3Xd&, Eigen::Matrix3Xd*)>;

Eigen::Matrix3Xd randomControlPoints(int count, unsigned seed, double scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-scale, scale);
  Eigen::Matrix3Xd q(3, count);
  for (int c = 0; c < count; ++c) q.col(c) = Eigen::Vector3d(0.8 * c + uniform(rng), uniform(rng), 1.0 + uniform(rng));
  return q;
}

// Central differences of the cost against the analytic gradient, entry by entry.
void expectGradientMatchesFiniteDifferences(const CostFunction& cost, const Eigen::Matrix3Xd& q, double tolerance) {
  Eigen::Matrix3Xd analytic = Eigen::Matrix3Xd::Zero(3, q.cols());
  const double value = cost(q, &analytic);
  EXPECT_TRUE(std::isfinite(value));
  Eigen::Matrix3Xd scratch(3, q.cols());
  const double h = 1e-6;
  double largest = 0.0;
  for (int c = 0; c < q.cols(); ++c) {
    for (int r = 0; r < 3; ++r) {
      Eigen::Matrix3Xd plus = q, minus = q;
      plus(r, c) += h;
      minus(r, c) -= h;
      scratch.setZero();
      const double f_plus = cost(plus, &scratch);
      scratch.setZero();
      const double f_minus = cost(minus, &scratch);
      const double numeric = (f_plus - f_minus) / (2 * h);
      EXPECT_NEAR(analytic(r, c), numeric, tolerance * (1.0 + std::fabs(numeric))) << "row " << r << " col " << c;
      largest = std::max(largest, std::fabs(numeric));
    }
  }
  EXPECT_GT(largest, 1e-3) << "the test case does not exercise the term";
}

}  // namespace

TEST(MarginPenalty, MatchesThePapersShape) {
  double slope;
  EXPECT_DOUBLE_EQ(marginPenalty(0.7, 0.5, &slope), 0.0);
  EXPECT_DOUBLE_EQ(slope, 0.0);
  EXPECT_DOUBLE_EQ(marginPenalty(0.5, 0.5, &slope), 0.0);
  EXPECT_DOUBLE_EQ(marginPenalty(0.0, 0.5, &slope), 0.25);  // rho / 2 on the surface
  EXPECT_DOUBLE_EQ(slope, -1.0);
  EXPECT_DOUBLE_EQ(marginPenalty(-0.5, 0.5, &slope), 1.0);  // (2 rho)^2 / (2 rho) inside
  EXPECT_DOUBLE_EQ(slope, -2.0);
  const double h = 1e-7;
  for (double xi = -1.0; xi < 1.0; xi += 0.0731) {
    marginPenalty(xi, 0.4, &slope);
    double unused;
    const double numeric = (marginPenalty(xi + h, 0.4, &unused) - marginPenalty(xi - h, 0.4, &unused)) / (2 * h);
    EXPECT_NEAR(slope, numeric, 1e-6) << xi;
  }
}

TEST(CostTerms, SmoothnessIsZeroOnAStraightUniformLineAndGradientMatches) {
  Eigen::Matrix3Xd line(3, 8);
  for (int c = 0; c < 8; ++c) line.col(c) = Eigen::Vector3d(0.5 * c, -0.2 * c, 1.0);
  Eigen::Matrix3Xd gradient = Eigen::Matrix3Xd::Zero(3, 8);
  EXPECT_NEAR(addSmoothnessCost(line, 1.0, &gradient), 0.0, 1e-20);
  EXPECT_NEAR(gradient.norm(), 0.0, 1e-12);
  // A quadratic (constant acceleration) also has zero jerk.
  for (int c = 0; c < 8; ++c) line.col(c) = Eigen::Vector3d(0.1 * c * c, 0.0, 0.0);
  EXPECT_NEAR(addSmoothnessCost(line, 1.0, &gradient), 0.0, 1e-20);
  expectGradientMatchesFiniteDifferences(
      [](const Eigen::Matrix3Xd& q, Eigen::Matrix3Xd* g) { return addSmoothnessCost(q, 2.5, g); },
      randomControlPoints(9, 1, 0.5), 1e-6);
}

TEST(CostTerms, CollisionPenalisesOnlyPointsWithinTheMarginAndGradientMatches) {
  const CylinderField field({{{2.0, 0.0}, 0.3}, {{4.0, 0.5}, 0.25}});
  Eigen::Matrix3Xd q(3, 3);
  q.col(0) = Eigen::Vector3d(2.0, 0.7, 1.0);   // 0.4 from the surface: inside the 0.5 margin
  q.col(1) = Eigen::Vector3d(2.0, 2.0, 1.0);   // far
  q.col(2) = Eigen::Vector3d(2.0, 0.1, 1.0);   // 0.2 inside the first cylinder
  Eigen::Matrix3Xd gradient = Eigen::Matrix3Xd::Zero(3, 3);
  const double cost = addCollisionCost(q, {0, 2}, field, 0.5, 1.0, &gradient);
  const double expected = std::pow(0.4 - 0.5, 2) / 1.0 + std::pow(-0.2 - 0.5, 2) / 1.0;
  EXPECT_NEAR(cost, expected, 1e-12);
  EXPECT_EQ(gradient.col(1).norm(), 0.0);
  // Moving away from the obstacle lowers the cost: the gradient points into it.
  EXPECT_LT(gradient(1, 0), 0.0);
  // Columns outside the range are not penalised.
  gradient.setZero();
  EXPECT_NEAR(addCollisionCost(q, {1, 1}, field, 0.5, 1.0, &gradient), 0.0, 1e-15);

  Eigen::Matrix3Xd near_obstacles(3, 6);
  near_obstacles << 1.5, 2.0, 2.45, 3.7, 4.0, 4.3,  //
      0.3, 0.45, -0.2, 0.6, 0.85, 0.1,                //
      1.0, 1.0, 1.0, 1.0, 1.0, 1.0;
  expectGradientMatchesFiniteDifferences(
      [&](const Eigen::Matrix3Xd& p, Eigen::Matrix3Xd* g) { return addCollisionCost(p, {1, 4}, field, 0.5, 3.0, g); },
      near_obstacles, 1e-6);
}

TEST(CostTerms, FeasibilityPenalisesPathSpeedNotAxesAndGradientMatches) {
  // Diagonal motion at 1.9 m/s per axis: 2.69 m/s path speed exceeds 2.5 although no axis does.
  Eigen::Matrix3Xd q(3, 4);
  for (int c = 0; c < 4; ++c) q.col(c) = Eigen::Vector3d(0.19 * c, 0.19 * c, 0.0);
  Eigen::Matrix3Xd gradient = Eigen::Matrix3Xd::Zero(3, 4);
  const double cost = addFeasibilityCost(q, 0.1, 2.5, 100.0, 1.0, &gradient);
  const double excess = 2 * 1.9 * 1.9 - 2.5 * 2.5;
  EXPECT_NEAR(cost, 3 * excess * excess, 1e-9);
  // Within the limits: no cost.
  gradient.setZero();
  EXPECT_EQ(addFeasibilityCost(q, 0.1, 3.0, 100.0, 1.0, &gradient), 0.0);
  EXPECT_EQ(gradient.norm(), 0.0);
  expectGradientMatchesFiniteDifferences(
      [](const Eigen::Matrix3Xd& p, Eigen::Matrix3Xd* g) { return addFeasibilityCost(p, 0.3, 1.5, 2.0, 0.7, g); },
      randomControlPoints(8, 3, 0.4), 1e-5);
}

TEST(CostTerms, FitnessAndFieldGradientsMatch) {
  const Eigen::Matrix3Xd reference = randomControlPoints(7, 4, 0.3);
  const Eigen::Matrix3Xd q = randomControlPoints(7, 5, 0.3);
  Eigen::Matrix3Xd gradient = Eigen::Matrix3Xd::Zero(3, 7);
  EXPECT_NEAR(addFitnessCost(reference, {0, 6}, reference, 1.0, &gradient), 0.0, 1e-20);
  expectGradientMatchesFiniteDifferences(
      [&](const Eigen::Matrix3Xd& p, Eigen::Matrix3Xd* g) { return addFitnessCost(p, {2, 4}, reference, 1.5, g); }, q,
      1e-6);
  const BowlField bowl(Eigen::Vector3d(2.0, 0.0, 1.5));
  gradient.setZero();
  Eigen::Matrix3Xd at_centre = Eigen::Matrix3Xd::Zero(3, 1);
  at_centre.col(0) = Eigen::Vector3d(2.0, 0.0, 1.5);
  Eigen::Matrix3Xd g1 = Eigen::Matrix3Xd::Zero(3, 1);
  EXPECT_NEAR(addFieldCost(at_centre, {0, 0}, bowl, 1.0, &g1), 0.0, 1e-20);
  expectGradientMatchesFiniteDifferences(
      [&](const Eigen::Matrix3Xd& p, Eigen::Matrix3Xd* g) { return addFieldCost(p, {1, 5}, bowl, 0.8, g); }, q, 1e-6);
}
