#include "active_hpe/planning/trajectory_clearance.h"

#include <algorithm>
#include <limits>

namespace active_hpe::planning {

double minimumClearance(const UniformBspline& spline, const DistanceField& distance, double spacing) {
  double clearance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d unused_gradient;
  forEachSampleAlong(spline, spacing, [&](double, const Eigen::Vector3d& p) {
    clearance = std::min(clearance, distance.distanceWithGradient(p, &unused_gradient));
    return true;
  });
  return clearance;
}

}  // namespace active_hpe::planning
