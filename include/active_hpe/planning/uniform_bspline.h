#pragma once
// A uniform (non-clamped) B-spline of any degree over control points of any dimension, the
// trajectory representation shared by the optimizer, the planner and the trajectory server.
// The knot vector is uniform with knots[degree] = 0, so the curve is defined on [0, duration()]
// (the layout of msg/Bspline.msg and of EGO-Planner's UniformBspline).

#include <Eigen/Core>

namespace active_hpe::planning {

class UniformBspline {
 public:
  // Highest supported degree: the basis is evaluated in fixed-size stack buffers (no allocation).
  static constexpr int kMaxDegree = 15;

  // control_points: dim x (n + 1) columns, n + 1 > degree (non-finite values are kept: they
  // evaluate to non-finite values); knot_span a normal (not denormal) finite number > 0 and the
  // duration finite. Throws std::invalid_argument otherwise.
  UniformBspline(Eigen::MatrixXd control_points, int degree, double knot_span);

  // Whether the constructor accepts knot_span for a spline of num_spans spans (control points
  // minus degree): for callers that validate untrusted input without catching exceptions.
  static bool isValidKnotSpan(double knot_span, int num_spans);

  // The position at t; t outside [0, duration()] (also +-infinity) is clamped; a NaN t throws
  // std::invalid_argument (as do the two below).
  Eigen::VectorXd evaluate(double t) const;
  // The derivative of the given order (0 = position) at t, without building derivative splines.
  Eigen::VectorXd evaluateDerivative(double t, int order) const;
  // The same into a caller's buffer of dimension() entries, without allocating (inner loops).
  void evaluateInto(double t, int order, Eigen::Ref<Eigen::VectorXd> value) const;

  // The first derivative, a B-spline of degree - 1 with the same knot span and duration.
  UniformBspline derivative() const;

  double duration() const { return numSpans() * knot_span_; }
  int degree() const { return degree_; }
  double knotSpan() const { return knot_span_; }
  int dimension() const { return static_cast<int>(control_points_.rows()); }
  int numControlPoints() const { return static_cast<int>(control_points_.cols()); }
  const Eigen::MatrixXd& controlPoints() const { return control_points_; }

  // The n + degree + 2 uniform knots, knots[degree] = 0.
  Eigen::VectorXd knots() const;

  // Fits a spline of `degree` whose value at t_k = k * sample_interval is samples.col(k)
  // (k = 0..K) and whose first / second derivatives at both ends are the given ones, in the
  // least-squares sense (a cubic has K + 3 control points for K + 5 conditions), with the end
  // positions and derivatives weighted 1000 times more than the interior samples. The result has
  // K + degree control points, knot span sample_interval and duration K * sample_interval.
  // Acceleration conditions need degree >= 2, velocity conditions degree >= 1; lower degrees
  // ignore them. Throws std::invalid_argument on mismatched sizes, fewer than 2 samples or a
  // sample_interval the constructor refuses as a knot span.
  static UniformBspline fit(const Eigen::MatrixXd& samples, double sample_interval,
                            const Eigen::VectorXd& start_velocity, const Eigen::VectorXd& start_acceleration,
                            const Eigen::VectorXd& end_velocity, const Eigen::VectorXd& end_acceleration,
                            int degree = 3);

  // The largest Euclidean norm over the control points of the given derivative (0 = position).
  // By the convex-hull property it bounds the norm of that derivative along the whole curve.
  double maxDerivativeNormBound(int order) const;

  // Time re-allocation: the smallest uniform slow-down factor r >= 1 such that the spline with
  // knot span r * knotSpan() keeps |velocity| <= max_velocity and |acceleration| <=
  // max_acceleration everywhere (path speed and acceleration magnitude, not per axis; bounded
  // with the convex hull of the derivative control points, so the guarantee is exact). The planner
  // re-times along the path instead (path_retiming.h) and keeps this as the last guard.
  double timeScaleForLimits(double max_velocity, double max_acceleration) const;
  UniformBspline withKnotSpan(double knot_span) const;
  UniformBspline reallocatedForLimits(double max_velocity, double max_acceleration) const;

  // Basis weights of the degree + 1 control points acting on one span, at local parameter
  // s in [0, 1], for the given derivative order (0 = position); writes degree + 1 values.
  // Exposed for the optimizer and the tests: the weights are the same for every span.
  static void basisWeights(int degree, double s, int derivative_order, double knot_span, double* weights);

 private:
  int numSpans() const { return numControlPoints() - degree_; }

  Eigen::MatrixXd control_points_;
  int degree_;
  double knot_span_;
};

}  // namespace active_hpe::planning
