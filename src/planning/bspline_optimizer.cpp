#include "active_hpe/planning/bspline_optimizer.h"

#include <LBFGS.h>

#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "active_hpe/planning/bspline_cost_terms.h"
#include "active_hpe/planning/trajectory_clearance.h"

namespace active_hpe::planning {

namespace {

void requirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("BsplineOptimizerConfig.") + name + " must be finite and > 0, got " +
                                std::to_string(value));
}

void requireNonNegative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("BsplineOptimizerConfig.") + name + " must be finite and >= 0, got " +
                                std::to_string(value));
}

}  // namespace

void BsplineOptimizerConfig::validate() const {
  requireNonNegative(smoothness_weight, "smoothness_weight");
  requireNonNegative(collision_weight, "collision_weight");
  requireNonNegative(feasibility_weight, "feasibility_weight");
  requireNonNegative(fitness_weight, "fitness_weight");
  requireNonNegative(field_weight, "field_weight");
  requireNonNegative(subject_weight, "subject_weight");
  requireNonNegative(visibility_weight, "visibility_weight");
  requirePositive(safety_margin, "safety_margin");
  requirePositive(max_velocity, "max_velocity");
  requirePositive(max_acceleration, "max_acceleration");
  if (max_iterations < 1) throw std::invalid_argument("BsplineOptimizerConfig.max_iterations must be >= 1");
  if (memory < 1) throw std::invalid_argument("BsplineOptimizerConfig.memory must be >= 1");
  requirePositive(relative_cost_decrease, "relative_cost_decrease");
  requireNonNegative(relative_gradient, "relative_gradient");
  if (!std::isfinite(min_clearance))
    throw std::invalid_argument("BsplineOptimizerConfig.min_clearance must be finite");
  requirePositive(check_spacing, "check_spacing");
  if (max_restarts < 0) throw std::invalid_argument("BsplineOptimizerConfig.max_restarts must be >= 0");
  if (max_rebounds < 0) throw std::invalid_argument("BsplineOptimizerConfig.max_rebounds must be >= 0");
  if (!(collision_weight_growth >= 1.0))
    throw std::invalid_argument("BsplineOptimizerConfig.collision_weight_growth must be >= 1");
}

const char* toString(OptimizationStatus status) {
  switch (status) {
    case OptimizationStatus::kSuccess: return "success";
    case OptimizationStatus::kInvalidInput: return "invalid input";
    case OptimizationStatus::kNonFiniteCost: return "non-finite cost";
    case OptimizationStatus::kNotConverged: return "not converged";
    case OptimizationStatus::kInCollision: return "in collision";
  }
  return "unknown";
}

BsplineOptimizer::BsplineOptimizer(const BsplineOptimizerConfig& config) : config_(config) { config_.validate(); }

double BsplineOptimizer::totalCost(const Eigen::Matrix3Xd& q, double knot_span, int degree,
                                   const DistanceField& distance, const CostTerms& terms,
                                   double collision_weight_scale, Eigen::Matrix3Xd* gradient) const {
  gradient->setZero(3, q.cols());
  const ColumnRange free{degree, static_cast<int>(q.cols()) - 1 - degree};
  double cost = addSmoothnessCost(q, config_.smoothness_weight, gradient);
  cost += addCollisionCost(q, free, distance, config_.safety_margin, config_.collision_weight * collision_weight_scale,
                           gradient);
  cost += addFeasibilityCost(q, knot_span, config_.max_velocity, config_.max_acceleration, config_.feasibility_weight,
                             gradient);
  if (terms.reference != nullptr && config_.fitness_weight > 0.0)
    cost += addFitnessCost(q, free, *terms.reference, config_.fitness_weight, gradient);
  if (terms.field != nullptr && config_.field_weight > 0.0)
    cost += addFieldCost(q, free, *terms.field, config_.field_weight, gradient);
  if (terms.subject != nullptr && config_.subject_weight > 0.0)
    cost += addFieldCost(q, free, *terms.subject, config_.subject_weight, gradient);
  if (terms.visibility != nullptr && config_.visibility_weight > 0.0)
    cost += addTimedFieldCost(q, free, knot_span, degree, *terms.visibility, config_.visibility_weight, gradient);
  return cost;
}

namespace {

// LBFGS++'s objective: the free control points as one vector; remembers the best point seen, since
// a failed line search leaves x at its last trial.
class FreeControlPointObjective {
 public:
  FreeControlPointObjective(const BsplineOptimizer& optimizer, Eigen::Matrix3Xd control_points, double knot_span,
                            int degree, const DistanceField& distance, const CostTerms& terms)
      : optimizer_(optimizer),
        q_(std::move(control_points)),
        gradient_(3, q_.cols()),
        knot_span_(knot_span),
        degree_(degree),
        distance_(distance),
        terms_(terms) {}

  int numFree() const { return static_cast<int>(q_.cols()) - 2 * degree_; }
  Eigen::VectorXd freeVector() const {
    Eigen::VectorXd x(3 * numFree());
    Eigen::Map<Eigen::Matrix3Xd>(x.data(), 3, numFree()) = q_.middleCols(degree_, numFree());
    return x;
  }
  void setCollisionWeightScale(double scale) { collision_weight_scale_ = scale; }
  void resetBest() { best_cost_ = std::numeric_limits<double>::infinity(); }

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    q_.middleCols(degree_, numFree()) = Eigen::Map<const Eigen::Matrix3Xd>(x.data(), 3, numFree());
    const double cost = optimizer_.totalCost(q_, knot_span_, degree_, distance_, terms_, collision_weight_scale_,
                                             &gradient_);
    Eigen::Map<Eigen::Matrix3Xd>(grad.data(), 3, numFree()) = gradient_.middleCols(degree_, numFree());
    if (cost < best_cost_) {
      best_cost_ = cost;
      best_x_ = x;
    }
    return cost;
  }

  double bestCost() const { return best_cost_; }
  const Eigen::VectorXd& bestVector() const { return best_x_; }
  // Control points at the best point seen.
  const Eigen::Matrix3Xd& bestControlPoints() {
    q_.middleCols(degree_, numFree()) = Eigen::Map<const Eigen::Matrix3Xd>(best_x_.data(), 3, numFree());
    return q_;
  }

 private:
  const BsplineOptimizer& optimizer_;
  Eigen::Matrix3Xd q_, gradient_;
  double knot_span_;
  int degree_;
  const DistanceField& distance_;
  const CostTerms& terms_;
  double collision_weight_scale_ = 1.0;
  double best_cost_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x_;
};

}  // namespace

OptimizationResult BsplineOptimizer::optimize(const UniformBspline& initial, const DistanceField& distance,
                                              const CostTerms& terms) const {
  OptimizationResult result;
  const int degree = initial.degree();
  if (initial.dimension() != 3 || initial.numControlPoints() <= 2 * degree) {
    result.message = "need a 3-D spline with more than 2 * degree control points";
    return result;
  }
  if (terms.reference != nullptr && terms.reference->cols() != initial.numControlPoints()) {
    result.message = "reference path has " + std::to_string(terms.reference->cols()) + " points for " +
                     std::to_string(initial.numControlPoints()) + " control points";
    return result;
  }

  // A non-finite cost or gradient at the start (NaN or overflowing control points, a field that
  // returns NaN) gives L-BFGS no point to keep: refuse it here rather than return a "best" point
  // that was never seen.
  {
    Eigen::Matrix3Xd gradient;
    const double cost = totalCost(initial.controlPoints(), initial.knotSpan(), degree, distance, terms, 1.0, &gradient);
    if (!std::isfinite(cost) || !gradient.allFinite()) {
      result.status = OptimizationStatus::kNonFiniteCost;
      result.cost = cost;
      result.message = "the cost or its gradient at the initial spline is not finite (cost " + std::to_string(cost) +
                       "; NaN or huge control points, or a field returning NaN)";
      return result;
    }
  }

  LBFGSpp::LBFGSParam<double> param;
  param.m = config_.memory;
  param.max_iterations = config_.max_iterations;
  param.epsilon = 1e-8;
  param.epsilon_rel = config_.relative_gradient;
  param.past = 3;
  param.delta = config_.relative_cost_decrease;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchNocedalWright> solver(param);

  FreeControlPointObjective objective(*this, initial.controlPoints(), initial.knotSpan(), degree, distance, terms);
  Eigen::VectorXd x = objective.freeVector();
  double collision_scale = 1.0;
  for (int run = 0;; ++run) {
    objective.setCollisionWeightScale(collision_scale);
    objective.resetBest();
    // A failed line search or a non-descent direction (kinks of the trilinear ESDF spoil the
    // curvature pairs) restarts L-BFGS from the best point with a fresh curvature estimate, at most
    // max_restarts times per run. LBFGS++ reports both as exceptions.
    bool converged = false;
    for (int restart = 0;; ++restart) {
      try {
        double cost = 0.0;
        const int iterations = solver.minimize(objective, x, cost);
        result.iterations += iterations;
        converged = iterations < config_.max_iterations;
        break;
      } catch (const std::exception& e) {
        x = objective.bestVector();
        if (restart >= config_.max_restarts) {
          result.message = e.what();
          break;
        }
      }
    }
    // Only a grown collision weight can overflow a cost that was finite at the start.
    if (!std::isfinite(objective.bestCost())) {
      result.status = OptimizationStatus::kNonFiniteCost;
      result.message = "every cost was non-finite with the collision weight scaled by " + std::to_string(collision_scale);
      return result;
    }
    UniformBspline trajectory(objective.bestControlPoints(), degree, initial.knotSpan());
    x = objective.freeVector();
    result.cost = objective.bestCost();
    result.rebounds = run;
    result.min_clearance = minimumClearance(trajectory, distance, config_.check_spacing);
    result.trajectory = std::move(trajectory);
    if (!converged) {
      result.status = OptimizationStatus::kNotConverged;
      if (result.message.empty()) result.message = "iteration cap reached";
      return result;
    }
    if (result.min_clearance >= config_.min_clearance) {
      result.status = OptimizationStatus::kSuccess;
      return result;
    }
    if (run >= config_.max_rebounds) {
      result.status = OptimizationStatus::kInCollision;
      result.message = "clearance " + std::to_string(result.min_clearance) + " m below " +
                       std::to_string(config_.min_clearance) + " m after " + std::to_string(run) + " rebounds";
      return result;
    }
    collision_scale *= config_.collision_weight_growth;
  }
}

}  // namespace active_hpe::planning
