#pragma once
// Test support for the mapping tests and the mapping benchmark: the occupancy-grid configuration their
// windows are built from.

#include <Eigen/Core>

#include "active_hpe/mapping/occupancy_grid.h"

namespace active_hpe::mapping::test_support {

// A window of `window_size` metres at `resolution`; everything else, and the inflation radius unless
// given, at the defaults.
inline OccupancyGridConfig gridConfig(double resolution, const Eigen::Vector3d& window_size,
                                      double inflation_radius = OccupancyGridConfig().inflation_radius) {
  OccupancyGridConfig config;
  config.resolution = resolution;
  config.window_size = window_size;
  config.inflation_radius = inflation_radius;
  return config;
}

}  // namespace active_hpe::mapping::test_support
