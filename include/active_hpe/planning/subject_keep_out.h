#pragma once
// The person being filmed is an obstacle that moves: a soft keep-out around the path the subject
// walks over the planning horizon (a vertical cylinder of radius `radius` swept from where the
// subject is to where it is predicted to be), as a field cost for the B-spline optimizer. It only
// pushes: a vehicle the subject has walked up to still gets a trajectory, one that backs away,
// where a hard obstacle would leave it without any.

#include <Eigen/Core>

#include "active_hpe/planning/field_interfaces.h"

namespace active_hpe::planning {

class SubjectKeepOut : public FieldCost {
 public:
  // from / to: the subject's root now and at the end of the horizon (z is ignored); radius > 0 (m).
  SubjectKeepOut(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius);

  // The paper's margin penalty c(d) with rho = radius on the horizontal distance d from p to the
  // swept axis; its gradient points towards the axis (the optimizer descends away from it).
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override;
  double horizontalDistance(const Eigen::Vector3d& p, Eigen::Vector2d* away = nullptr) const;
  double radius() const { return radius_; }

 private:
  Eigen::Vector2d from_, to_;
  double radius_;
};

}  // namespace active_hpe::planning
