#pragma once
// Gradient-based B-spline trajectory optimisation (EGO-Planner's formulation): the control points
// of a uniform 3-D B-spline are the decision variables, the first and last `degree` of them stay
// fixed (they carry the boundary position, velocity and acceleration), and the cost is
//   smoothness (jerk) + collision (the paper's c() on the ESDF below a safety margin)
//   + feasibility (path speed / acceleration above the limits) + fitness to the front-end path
//   + a pluggable field term (J_pose) + a second one for the subject's keep-out (subject_keep_out.h)
//   + the subject's line of sight (subject_visibility.h).
// The solver is LBFGS++'s L-BFGS with a strong-Wolfe (Nocedal-Wright) line search, capped by
// iterations (never by wall clock, so results do not depend on the machine); a failed line search
// restarts it from the best point (max_restarts). The result is then checked densely along the
// continuous curve; if it comes closer than min_clearance the collision weight grows and the
// optimisation restarts from the last iterate (at most max_rebounds times). Anything short of a
// converged, clear curve is reported as a failure.

#include <Eigen/Core>

#include <optional>
#include <string>

#include "active_hpe/planning/field_interfaces.h"
#include "active_hpe/planning/uniform_bspline.h"

namespace active_hpe::planning {

struct BsplineOptimizerConfig {
  double smoothness_weight = 1.0;
  double collision_weight = 20.0;
  double feasibility_weight = 0.0;
  double fitness_weight = 0.0;   // 0: ignore the reference path
  double field_weight = 1.0;     // lambda_p of J_pose, when a field is given
  double subject_weight = 20.0;  // of the subject's keep-out, when one is given
  double visibility_weight = 2.0;  // of the subject's line of sight, when one is given
  double safety_margin = 0.5;    // m: rho of the collision penalty
  double max_velocity = 2.0;     // m/s, path speed
  double max_acceleration = 3.0; // m/s^2, magnitude
  int max_iterations = 1000;      // per L-BFGS run
  int memory = 6;                // L-BFGS correction pairs
  int max_restarts = 2;          // L-BFGS restarts from the best point after a failed line search
  double relative_cost_decrease = 1e-3;  // converged when the cost falls less than this (relative) over 3 iterations
  double relative_gradient = 1e-5;       // or when |gradient| <= this * |x|
  double min_clearance = 0.15;   // m: the accepted distance of the dense check of the curve
  double check_spacing = 0.05;   // m of arc between samples of the dense check
  int max_rebounds = 3;          // re-optimisations with a larger collision weight
  double collision_weight_growth = 4.0;

  void validate() const;  // throws std::invalid_argument naming the bad field
};

enum class OptimizationStatus {
  kSuccess,
  kInvalidInput,   // not 3-D, or too few control points to have free ones
  kNonFiniteCost,  // the cost or its gradient at the initial spline is NaN or infinite (no trajectory)
  kNotConverged,   // iteration cap or line-search failure
  kInCollision,    // converged, but the curve comes closer than min_clearance
};

const char* toString(OptimizationStatus status);

struct OptimizationResult {
  OptimizationStatus status = OptimizationStatus::kInvalidInput;
  // The last iterate, also on failure (for diagnostics); empty for kInvalidInput and for a cost
  // that is non-finite already at the initial spline (kNonFiniteCost).
  std::optional<UniformBspline> trajectory;
  int iterations = 0;  // L-BFGS iterations over all runs
  int rebounds = 0;
  double cost = 0.0;
  double min_clearance = 0.0;  // of the dense check
  std::string message;
  bool ok() const { return status == OptimizationStatus::kSuccess; }
};

// The optional terms of the cost, each may be null.
struct CostTerms {
  const Eigen::Matrix3Xd* reference = nullptr;  // 3 x N target positions for the fitness term
  const FieldCost* field = nullptr;             // J_pose
  const FieldCost* subject = nullptr;           // the subject's keep-out
  const TimedFieldCost* visibility = nullptr;   // the subject's line of sight
};

class BsplineOptimizer {
 public:
  explicit BsplineOptimizer(const BsplineOptimizerConfig& config = {});
  const BsplineOptimizerConfig& config() const { return config_; }

  // terms.reference, when given, has as many columns as the spline has control points.
  OptimizationResult optimize(const UniformBspline& initial, const DistanceField& distance,
                              const CostTerms& terms = {}) const;

  // The total cost and its gradient with respect to every control point (fixed ones included),
  // with the configured weights scaled by collision_weight_scale; for tests and diagnostics.
  double totalCost(const Eigen::Matrix3Xd& control_points, double knot_span, int degree,
                   const DistanceField& distance, const CostTerms& terms, double collision_weight_scale,
                   Eigen::Matrix3Xd* gradient) const;

 private:
  BsplineOptimizerConfig config_;
};

}  // namespace active_hpe::planning
