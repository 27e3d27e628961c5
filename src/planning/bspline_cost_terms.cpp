#include "active_hpe/planning/bspline_cost_terms.h"

#include "active_hpe/planning/margin_penalty.h"

namespace active_hpe::planning {

double addSmoothnessCost(const Eigen::Matrix3Xd& q, double weight, Eigen::Matrix3Xd* gradient) {
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 3 < q.cols(); ++i) {
    const Eigen::Vector3d jerk = q.col(i + 3) - 3.0 * q.col(i + 2) + 3.0 * q.col(i + 1) - q.col(i);
    cost += jerk.squaredNorm();
    const Eigen::Vector3d g = 2.0 * weight * jerk;
    gradient->col(i + 3) += g;
    gradient->col(i + 2) -= 3.0 * g;
    gradient->col(i + 1) += 3.0 * g;
    gradient->col(i) -= g;
  }
  return weight * cost;
}

double addCollisionCost(const Eigen::Matrix3Xd& q, ColumnRange range, const DistanceField& distance,
                        double safety_margin, double weight, Eigen::Matrix3Xd* gradient) {
  double cost = 0.0;
  Eigen::Vector3d distance_gradient;
  for (int i = range.first; i <= range.last; ++i) {
    const double d = distance.distanceWithGradient(q.col(i), &distance_gradient);
    double slope;
    cost += marginPenalty(d, safety_margin, &slope);
    if (slope != 0.0) gradient->col(i) += weight * slope * distance_gradient;
  }
  return weight * cost;
}

namespace {

// (|v|^2 - limit^2)^2 above the limit; adds its gradient with respect to v, times `scale`.
double excessPenalty(const Eigen::Vector3d& v, double limit, double scale, Eigen::Vector3d* gradient_v) {
  const double excess = v.squaredNorm() - limit * limit;
  if (excess <= 0.0) {
    gradient_v->setZero();
    return 0.0;
  }
  *gradient_v = scale * 4.0 * excess * v;
  return excess * excess;
}

}  // namespace

double addFeasibilityCost(const Eigen::Matrix3Xd& q, double knot_span, double max_velocity,
                          double max_acceleration, double weight, Eigen::Matrix3Xd* gradient) {
  double cost = 0.0;
  const double inverse_span = 1.0 / knot_span;
  const double inverse_span_squared = inverse_span * inverse_span;
  Eigen::Vector3d g;
  for (Eigen::Index i = 0; i + 1 < q.cols(); ++i) {
    const Eigen::Vector3d velocity = (q.col(i + 1) - q.col(i)) * inverse_span;
    cost += excessPenalty(velocity, max_velocity, weight * inverse_span, &g);
    gradient->col(i + 1) += g;
    gradient->col(i) -= g;
  }
  for (Eigen::Index i = 0; i + 2 < q.cols(); ++i) {
    const Eigen::Vector3d acceleration = (q.col(i + 2) - 2.0 * q.col(i + 1) + q.col(i)) * inverse_span_squared;
    cost += excessPenalty(acceleration, max_acceleration, weight * inverse_span_squared, &g);
    gradient->col(i + 2) += g;
    gradient->col(i + 1) -= 2.0 * g;
    gradient->col(i) += g;
  }
  return weight * cost;
}

double addFitnessCost(const Eigen::Matrix3Xd& q, ColumnRange range, const Eigen::Matrix3Xd& reference,
                      double weight, Eigen::Matrix3Xd* gradient) {
  double cost = 0.0;
  for (int i = range.first; i <= range.last; ++i) {
    const Eigen::Vector3d offset = q.col(i) - reference.col(i);
    cost += offset.squaredNorm();
    gradient->col(i) += 2.0 * weight * offset;
  }
  return weight * cost;
}

double addFieldCost(const Eigen::Matrix3Xd& q, ColumnRange range, const FieldCost& field, double weight,
                    Eigen::Matrix3Xd* gradient) {
  double cost = 0.0;
  Eigen::Vector3d field_gradient;
  for (int i = range.first; i <= range.last; ++i) {
    cost += field.valueAndGradient(q.col(i), &field_gradient);
    gradient->col(i) += weight * field_gradient;
  }
  return weight * cost;
}

double addTimedFieldCost(const Eigen::Matrix3Xd& q, ColumnRange range, double knot_span, int degree,
                         const TimedFieldCost& field, double weight, Eigen::Matrix3Xd* gradient) {
  double cost = 0.0;
  Eigen::Vector3d field_gradient;
  for (int i = range.first; i <= range.last; ++i) {
    // The Greville abscissa of control point i: the mean of the knots it spans, the domain from 0.
    const double time = knot_span * (i - 0.5 * (degree - 1));
    cost += field.valueAndGradient(time, q.col(i), &field_gradient);
    gradient->col(i) += weight * field_gradient;
  }
  return weight * cost;
}

}  // namespace active_hpe::planning
