#include "active_hpe/planning/observed_space.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::planning {

void ObservedSpaceConfig::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("ObservedSpaceConfig." + what);
  };
  require(body_radius > 0.0 && std::isfinite(body_radius), "body_radius must be finite and > 0");
  require(body_half_height >= 0.0 && body_half_height <= body_radius, "body_half_height must be in [0, body_radius]");
  require(stop_margin >= 0.0 && std::isfinite(stop_margin), "stop_margin must be finite and >= 0");
}

bool isObserved(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& direction,
                const Eigen::Vector3d& start, const ObservedSpaceConfig& config, bool coarse) {
  const double radius = config.body_radius, half_height = config.body_half_height;
  constexpr double kRounding = 1.0 + 1e-6;  // the start's own cross-section stays exempt
  const auto observed = [&](const Eigen::Vector3d& q) {
    const bool at_start = (q - start).head<2>().norm() <= radius * kRounding &&
                          std::abs(q.z() - start.z()) <= half_height * kRounding + 1e-9;
    return at_start || grid.isObservedFree(q) || grid.isOccupied(q);
  };
  if (direction.isZero()) return observed(p);
  // The cross-section across the direction of travel: body_radius to each side, body_half_height up
  // and down (both horizontal when climbing or descending), sampled at most half a cell apart so that
  // every cell it meets holds a checked point.
  const bool vertical = std::abs(direction.z()) > 0.9;
  const Eigen::Vector3d side = vertical ? Eigen::Vector3d::UnitX() : direction.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = vertical ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const double height = vertical ? radius : half_height;
  const double step = coarse ? std::max(radius, height) : 0.5 * grid.resolution();
  const int side_steps = static_cast<int>(std::ceil(radius / step)), up_steps = static_cast<int>(std::ceil(height / step));
  for (int i = -side_steps; i <= side_steps; ++i)
    for (int j = -up_steps; j <= up_steps; ++j) {
      const double a = radius * i / side_steps, b = up_steps > 0 ? height * j / up_steps : 0.0;
      if (!observed(p + a * side + b * up)) return false;
    }
  return true;
}

namespace {

// The index of the first sample from `first` on that is not observed, the start exempted being
// the sample `first`; -1 when all are.
int firstUnobservedSample(const SampledPath& path, int first, const mapping::OccupancyGrid& grid,
                          const ObservedSpaceConfig& config) {
  for (int k = first; k < path.size(); ++k)
    if (!isObserved(grid, path.positions[k], path.directions[k], path.positions[first], config)) return k;
  return -1;
}

}  // namespace

std::optional<double> firstUnobservedArcLength(const SampledPath& path, const mapping::OccupancyGrid& grid,
                                               const ObservedSpaceConfig& config) {
  if (path.size() == 0) return std::nullopt;
  const int k = firstUnobservedSample(path, 0, grid, config);
  if (k < 0) return std::nullopt;
  return path.arc_lengths[k];
}

bool remainsObserved(const UniformBspline& trajectory, double from, const mapping::OccupancyGrid& grid,
                     const ObservedSpaceConfig& config, double spacing) {
  const SampledPath path = samplePath(trajectory, spacing);
  int first = 0;
  while (first + 1 < path.size() && path.times[first + 1] <= from) ++first;
  return path.size() == 0 || firstUnobservedSample(path, first, grid, config) < 0;
}

}  // namespace active_hpe::planning
