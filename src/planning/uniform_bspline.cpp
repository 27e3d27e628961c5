#include "active_hpe/planning/uniform_bspline.h"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::planning {

// A span must be a normal positive number and the duration finite: a denormal span overflows the
// derivative weights (1 / span^order), an infinite duration leaves evaluation's span index unbounded.
bool UniformBspline::isValidKnotSpan(double knot_span, int num_spans) {
  return knot_span > 0.0 && std::isnormal(knot_span) && std::isfinite(num_spans * knot_span);
}

namespace {

void requireValidKnotSpan(double knot_span, int num_spans, const char* caller) {
  if (!UniformBspline::isValidKnotSpan(knot_span, num_spans))
    throw std::invalid_argument(std::string(caller) + ": knot span must be a finite, normal number > 0 and the duration " +
                                std::to_string(num_spans) + " x " + std::to_string(knot_span) + " s finite");
}

}  // namespace

UniformBspline::UniformBspline(Eigen::MatrixXd control_points, int degree, double knot_span)
    : control_points_(std::move(control_points)), degree_(degree), knot_span_(knot_span) {
  if (degree_ < 0 || degree_ > kMaxDegree)
    throw std::invalid_argument("UniformBspline: degree must be in [0, " + std::to_string(kMaxDegree) + "], got " +
                                std::to_string(degree_));
  if (control_points_.rows() < 1 || control_points_.cols() <= degree_)
    throw std::invalid_argument("UniformBspline: need more than degree (" + std::to_string(degree_) +
                                ") control points, got " + std::to_string(control_points_.cols()));
  requireValidKnotSpan(knot_span_, numSpans(), "UniformBspline");
}

void UniformBspline::basisWeights(int degree, double s, int derivative_order, double knot_span, double* weights) {
  const int q = degree - derivative_order;  // degree of the derivative's basis
  std::array<double, kMaxDegree + 2> basis{}, left{}, right{};
  // Piegl & Tiller's BasisFuns (A2.2) on the local uniform knots u_k = k - q of the span [0, 1].
  basis[0] = 1.0;
  for (int j = 1; j <= q; ++j) {
    left[j] = s + j - 1;
    right[j] = j - s;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = basis[r] / (right[r + 1] + left[j - r]);
      basis[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    basis[j] = saved;
  }
  // Each derivative level is a B-spline of the differences (P[i+1] - P[i]) / knot_span: spread
  // the lower-degree weights back onto the original control points.
  int count = q + 1;
  for (int level = 0; level < derivative_order; ++level) {
    basis[count] = 0.0;
    for (int i = count; i >= 0; --i) basis[i] = ((i > 0 ? basis[i - 1] : 0.0) - basis[i]) / knot_span;
    ++count;
  }
  std::copy(basis.begin(), basis.begin() + degree + 1, weights);
}

Eigen::VectorXd UniformBspline::evaluate(double t) const { return evaluateDerivative(t, 0); }

Eigen::VectorXd UniformBspline::evaluateDerivative(double t, int order) const {
  Eigen::VectorXd value(dimension());
  evaluateInto(t, order, value);
  return value;
}

void UniformBspline::evaluateInto(double t, int order, Eigen::Ref<Eigen::VectorXd> value) const {
  if (order < 0) throw std::invalid_argument("UniformBspline::evaluateInto: order must be >= 0");
  if (value.size() != dimension()) throw std::invalid_argument("UniformBspline::evaluateInto: wrong buffer size");
  if (std::isnan(t)) throw std::invalid_argument("UniformBspline::evaluateInto: t is NaN");
  value.setZero();
  if (order > degree_) return;
  // The duration is finite (constructor), so u is in [0, numSpans()] up to rounding; the span index
  // is clamped as a double, before the conversion to int.
  const double u = std::clamp(t, 0.0, duration()) / knot_span_;
  const int span = static_cast<int>(std::clamp(std::floor(u), 0.0, static_cast<double>(numSpans() - 1)));
  std::array<double, kMaxDegree + 1> weights;
  basisWeights(degree_, u - span, order, knot_span_, weights.data());
  for (int r = 0; r <= degree_; ++r) value += weights[r] * control_points_.col(span + r);
}

UniformBspline UniformBspline::derivative() const {
  if (degree_ == 0) throw std::logic_error("UniformBspline::derivative: a degree-0 spline has no B-spline derivative");
  const int n = numControlPoints();
  Eigen::MatrixXd differences =
      (control_points_.rightCols(n - 1) - control_points_.leftCols(n - 1)) / knot_span_;
  return UniformBspline(std::move(differences), degree_ - 1, knot_span_);
}

Eigen::VectorXd UniformBspline::knots() const {
  const int count = numControlPoints() + degree_ + 1;
  Eigen::VectorXd result(count);
  for (int i = 0; i < count; ++i) result[i] = (i - degree_) * knot_span_;
  return result;
}

UniformBspline UniformBspline::fit(const Eigen::MatrixXd& samples, double sample_interval,
                                   const Eigen::VectorXd& start_velocity, const Eigen::VectorXd& start_acceleration,
                                   const Eigen::VectorXd& end_velocity, const Eigen::VectorXd& end_acceleration,
                                   int degree) {
  const int dim = static_cast<int>(samples.rows());
  const int last = static_cast<int>(samples.cols()) - 1;  // K
  if (last < 1) throw std::invalid_argument("UniformBspline::fit: need at least 2 samples");
  requireValidKnotSpan(sample_interval, last, "UniformBspline::fit");
  for (const Eigen::VectorXd* v : {&start_velocity, &start_acceleration, &end_velocity, &end_acceleration})
    if (v->size() != dim) throw std::invalid_argument("UniformBspline::fit: boundary derivative size != sample dimension");
  if (degree < 1 || degree > kMaxDegree)
    throw std::invalid_argument("UniformBspline::fit: degree must be in [1, " + std::to_string(kMaxDegree) + "]");

  const int num_points = last + degree;
  const int derivative_rows = 2 * std::min(degree, 2);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(last + 1 + derivative_rows, num_points);
  Eigen::MatrixXd b(a.rows(), dim);
  std::array<double, kMaxDegree + 1> weights;
  // Sample k sits at the start of span k (s = 0); the last one at the end of span K - 1 (s = 1).
  const auto add_row = [&](int row, int span, double s, int order, const Eigen::VectorXd& value, double weight) {
    basisWeights(degree, s, order, sample_interval, weights.data());
    for (int r = 0; r <= degree; ++r) a(row, span + r) = weight * weights[r];
    b.row(row) = weight * value.transpose();
  };
  // The boundary states weigh much more than the interior samples: a replanned trajectory must
  // start where the vehicle is, at its velocity, and end at the goal; the residual of an
  // over-determined fit goes to the interior.
  constexpr double kBoundaryWeight = 1e3;
  // Fit offsets from the first sample so that an under-determined (high-degree) fit stays
  // translation invariant.
  const Eigen::VectorXd origin = samples.col(0);
  add_row(0, 0, 0.0, 0, samples.col(0) - origin, kBoundaryWeight);
  for (int k = 1; k < last; ++k) add_row(k, k, 0.0, 0, samples.col(k) - origin, 1.0);
  add_row(last, last - 1, 1.0, 0, samples.col(last) - origin, kBoundaryWeight);
  int row = last + 1;
  add_row(row++, 0, 0.0, 1, start_velocity, kBoundaryWeight);
  add_row(row++, last - 1, 1.0, 1, end_velocity, kBoundaryWeight);
  if (degree >= 2) {
    add_row(row++, 0, 0.0, 2, start_acceleration, kBoundaryWeight);
    add_row(row++, last - 1, 1.0, 2, end_acceleration, kBoundaryWeight);
  }
  Eigen::MatrixXd offsets = a.completeOrthogonalDecomposition().solve(b);
  Eigen::MatrixXd control_points = offsets.transpose().colwise() + origin;
  return UniformBspline(std::move(control_points), degree, sample_interval);
}

double UniformBspline::maxDerivativeNormBound(int order) const {
  if (order < 0) throw std::invalid_argument("UniformBspline::maxDerivativeNormBound: order must be >= 0");
  if (order > degree_) return 0.0;
  const int n = numControlPoints();
  // The order-th finite differences of the control points, scaled: the derivative spline's points.
  Eigen::MatrixXd points = control_points_;
  for (int level = 0; level < order; ++level)
    points = ((points.rightCols(n - level - 1) - points.leftCols(n - level - 1)) / knot_span_).eval();
  return points.colwise().norm().maxCoeff();
}

double UniformBspline::timeScaleForLimits(double max_velocity, double max_acceleration) const {
  if (!(max_velocity > 0.0)) throw std::invalid_argument("UniformBspline::timeScaleForLimits: max_velocity must be > 0");
  if (!(max_acceleration > 0.0))
    throw std::invalid_argument("UniformBspline::timeScaleForLimits: max_acceleration must be > 0");
  // Stretching time by r divides velocities by r and accelerations by r^2.
  const double velocity_ratio = maxDerivativeNormBound(1) / max_velocity;
  const double acceleration_ratio = maxDerivativeNormBound(2) / max_acceleration;
  return std::max({1.0, velocity_ratio, std::sqrt(acceleration_ratio)});
}

UniformBspline UniformBspline::withKnotSpan(double knot_span) const {
  return UniformBspline(control_points_, degree_, knot_span);
}

UniformBspline UniformBspline::reallocatedForLimits(double max_velocity, double max_acceleration) const {
  return withKnotSpan(knot_span_ * timeScaleForLimits(max_velocity, max_acceleration));
}

}  // namespace active_hpe::planning
