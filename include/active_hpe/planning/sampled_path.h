#pragma once
// A 3-D position spline sampled densely along its own path: the time, arc length, position and
// direction of travel of each sample. The geometric view of a trajectory that re-timing
// (path_retiming.h) and the observed-space check (observed_space.h) work on.

#include <Eigen/Core>

#include <vector>

#include "active_hpe/planning/uniform_bspline.h"

namespace active_hpe::planning {

struct SampledPath {
  std::vector<double> times;           // s on the spline, increasing, both ends included
  std::vector<double> arc_lengths;     // m from the start, non-decreasing
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> velocities;
  // Unit direction of travel; where the spline stands still, the nearest direction it moves in
  // (zero if it never moves).
  std::vector<Eigen::Vector3d> directions;

  int size() const { return static_cast<int>(times.size()); }
};

// Samples a 3-D spline (throws std::invalid_argument otherwise) at most `spacing` metres of arc
// apart (bounded with the convex hull of the velocity control points), both ends included.
SampledPath samplePath(const UniformBspline& spline, double spacing);

}  // namespace active_hpe::planning
