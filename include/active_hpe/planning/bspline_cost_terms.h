#pragma once
// The cost terms of the B-spline optimizer over a 3 x N matrix of control points (EGO-Planner's
// formulation: penalties on control points, whose convex hulls contain the curve). Each term
// returns weight * cost and ADDS weight * d(cost)/d(control points) to *gradient, so that the
// optimizer sums them into one buffer without allocating. Terms that act on positions only touch
// the columns [first, last] (the free control points); the others couple neighbours and touch
// every column they involve (the optimizer ignores the gradient of fixed columns).

#include <Eigen/Core>

#include "active_hpe/planning/field_interfaces.h"

namespace active_hpe::planning {

// Columns [first, last] of the control points that a position term acts on.
struct ColumnRange {
  int first;
  int last;
};

// Smoothness: sum of squared third differences ||q[i+3] - 3 q[i+2] + 3 q[i+1] - q[i]||^2 (the jerk
// control points of a cubic, up to the constant 1 / knot_span^3).
double addSmoothnessCost(const Eigen::Matrix3Xd& q, double weight, Eigen::Matrix3Xd* gradient);

// Collision: sum over the range of c(d(q[i])) with the paper's shape c and rho = safety_margin,
// d the signed obstacle distance.
double addCollisionCost(const Eigen::Matrix3Xd& q, ColumnRange range, const DistanceField& distance,
                        double safety_margin, double weight, Eigen::Matrix3Xd* gradient);

// Feasibility: for each velocity control point v = (q[i+1] - q[i]) / knot_span with |v| > max_velocity,
// (|v|^2 - max_velocity^2)^2; likewise for acceleration points (q[i+2] - 2 q[i+1] + q[i]) / knot_span^2.
// Magnitudes, not per axis: the limits hold on the path speed.
double addFeasibilityCost(const Eigen::Matrix3Xd& q, double knot_span, double max_velocity,
                          double max_acceleration, double weight, Eigen::Matrix3Xd* gradient);

// Fitness to the front end: sum over the range of ||q[i] - reference[i]||^2.
double addFitnessCost(const Eigen::Matrix3Xd& q, ColumnRange range, const Eigen::Matrix3Xd& reference,
                      double weight, Eigen::Matrix3Xd* gradient);

// A pluggable field (J_pose): sum over the range of field(q[i]).
double addFieldCost(const Eigen::Matrix3Xd& q, ColumnRange range, const FieldCost& field, double weight,
                    Eigen::Matrix3Xd* gradient);

// A field that depends on time (the subject's line of sight): sum over the range of
// field(t[i], q[i]), t[i] the time along the spline (from the start of its domain) nearest q[i].
double addTimedFieldCost(const Eigen::Matrix3Xd& q, ColumnRange range, double knot_span, int degree,
                         const TimedFieldCost& field, double weight, Eigen::Matrix3Xd* gradient);

}  // namespace active_hpe::planning
