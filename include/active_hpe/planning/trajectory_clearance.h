#pragma once
// Dense checks of a continuous trajectory (the optimizer penalises control points only, so the
// result is verified along the curve itself before anyone flies it).

#include <cmath>

#include "active_hpe/planning/field_interfaces.h"
#include "active_hpe/planning/uniform_bspline.h"

namespace active_hpe::planning {

// Sample times of a 3-D spline (throws std::invalid_argument otherwise) such that consecutive samples are at most `spacing` metres apart
// (bounded with the convex hull of the velocity control points), both ends included; calls
// visit(t, position) for each and stops early when visit returns false. Returns false if stopped.
template <typename Visitor>
bool forEachSampleAlong(const UniformBspline& spline, double spacing, Visitor&& visit) {
  const double speed_bound = spline.maxDerivativeNormBound(1);
  const double duration = spline.duration();
  const int steps = speed_bound > 0.0 ? static_cast<int>(std::ceil(duration * speed_bound / spacing)) : 0;
  Eigen::Vector3d position;
  for (int k = 0; k <= steps; ++k) {
    const double t = steps > 0 ? duration * k / steps : 0.0;
    spline.evaluateInto(t, 0, position);
    if (!visit(t, position)) return false;
  }
  return true;
}

// The smallest signed distance of the curve to obstacles, sampled every `spacing` metres at most.
double minimumClearance(const UniformBspline& spline, const DistanceField& distance, double spacing);

}  // namespace active_hpe::planning
