#pragma once
// What the B-spline optimizer needs from the world, as small interfaces so that the optimizer does
// not depend on one map type: the mapping module's ESDF, an analytic field in a test, or the P-ESDF
// of the perception term all plug in here.

#include <Eigen/Core>

namespace active_hpe::planning {

// A signed distance to obstacles (metres, negative inside) with its spatial gradient.
class DistanceField {
 public:
  virtual ~DistanceField() = default;
  virtual double distanceWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const = 0;
};

// A pluggable cost over space, summed over the optimised control points with a weight (J_pose:
// the P-ESDF with the paper's c(p) shape). Returns the cost at p and writes its gradient.
class FieldCost {
 public:
  virtual ~FieldCost() = default;
  virtual double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const = 0;
};

// A cost on where the vehicle is at a time along the trajectory (s from its start), for what depends
// on when it is there: the line of sight to a subject who walks on. The optimizer gives each control
// point the time the curve passes nearest to it.
class TimedFieldCost {
 public:
  virtual ~TimedFieldCost() = default;
  virtual double valueAndGradient(double time, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const = 0;
};

}  // namespace active_hpe::planning
