#include "active_hpe/planning/sampled_path.h"

#include "active_hpe/planning/trajectory_clearance.h"

namespace active_hpe::planning {

SampledPath samplePath(const UniformBspline& spline, double spacing) {
  SampledPath path;
  Eigen::Vector3d velocity;
  forEachSampleAlong(spline, spacing, [&](double t, const Eigen::Vector3d& p) {
    spline.evaluateInto(t, 1, velocity);
    path.arc_lengths.push_back(path.positions.empty() ? 0.0
                                                      : path.arc_lengths.back() + (p - path.positions.back()).norm());
    path.times.push_back(t);
    path.positions.push_back(p);
    path.velocities.push_back(velocity);
    return true;
  });
  // Directions: the velocity's, else (standing still, e.g. a start from hover) the next moving
  // sample's, else the previous one's.
  constexpr double kStill = 1e-6;  // m/s
  const int n = path.size();
  path.directions.assign(n, Eigen::Vector3d::Zero());
  for (int k = n - 1; k >= 0; --k) {
    if (path.velocities[k].norm() > kStill) path.directions[k] = path.velocities[k].normalized();
    else if (k + 1 < n) path.directions[k] = path.directions[k + 1];
  }
  for (int k = 1; k < n; ++k)
    if (path.directions[k].isZero()) path.directions[k] = path.directions[k - 1];
  return path;
}

}  // namespace active_hpe::planning
