#pragma once
// Hand-made fields with known values and gradients for the planning tests.

#include <Eigen/Core>

#include <algorithm>
#include <limits>
#include <vector>

#include "active_hpe/planning/field_interfaces.h"

namespace active_hpe::planning::test {

// Vertical cylinders of infinite height: signed distance to the nearest surface.
class CylinderField : public DistanceField {
 public:
  struct Cylinder {
    Eigen::Vector2d center;
    double radius;
  };
  explicit CylinderField(std::vector<Cylinder> cylinders) : cylinders_(std::move(cylinders)) {}

  double distanceWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override {
    double best = std::numeric_limits<double>::infinity();
    gradient->setZero();
    for (const Cylinder& c : cylinders_) {
      const Eigen::Vector2d offset = p.head<2>() - c.center;
      const double norm = offset.norm();
      const double d = norm - c.radius;
      if (d < best) {
        best = d;
        *gradient = norm > 0.0 ? Eigen::Vector3d(offset.x() / norm, offset.y() / norm, 0.0) : Eigen::Vector3d::UnitX();
      }
    }
    return best;
  }

 private:
  std::vector<Cylinder> cylinders_;
};

// A smooth bowl: |p - centre|^2 (a stand-in for J_pose).
class BowlField : public FieldCost {
 public:
  explicit BowlField(const Eigen::Vector3d& centre) : centre_(centre) {}
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override {
    *gradient = 2.0 * (p - centre_);
    return (p - centre_).squaredNorm();
  }

 private:
  Eigen::Vector3d centre_;
};

}  // namespace active_hpe::planning::test
