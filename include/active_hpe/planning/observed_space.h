#pragma once
// Commit only to motion the sensor has vouched for. Planning stays optimistic about unknown space
// farther away (Fast-Planner / EGO-Planner: a goal behind unseen space is still reachable), but the
// trajectory that is flown must be able to stop before it enters space the depth camera has not
// observed (RAPTOR's rule, Zhou et al. 2021: never be unable to stop inside known space); near the
// vehicle the front end keeps to observed space too. With a camera that looks at the person, motion
// sideways or backwards runs into exactly such space.
//
// A path point counts as observed when every cell of the body's cross-section across the direction
// of travel is observed free or occupied in the occupancy grid (occupied cells are the ESDF's
// business); a cell with returns the map has not yet called occupied is not free. The body is flat, as a quadrotor is: body_radius to each side, body_half_height
// above and below. Points of the body's cylinder at the start are exempt: the vehicle is there now,
// and a camera never sees behind itself.

#include <optional>

#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/sampled_path.h"

namespace active_hpe::planning {

struct ObservedSpaceConfig {
  bool enabled = false;        // false: unknown space is free (a complete prior map, or a test scene)
  double body_radius = 0.3;    // m: the tube around the path that must have been observed, sideways
  double body_half_height = 0.1;  // m: and above and below it
  double stop_margin = 0.2;    // m kept between the planned stop and the first unobserved point
  void validate() const;       // throws std::invalid_argument naming the bad field
};

// Whether the body's cross-section across `direction` (unit, or zero: the point alone) at p is
// observed, with the start's exemption. Sampled half a cell apart, so every cell it meets is
// checked; `coarse`: only its centre line, edges and corners (a search's quick test, which the
// exact one confirms later).
bool isObserved(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& direction,
                const Eigen::Vector3d& start, const ObservedSpaceConfig& config, bool coarse = false);

// The arc length of the first sample of `path` that is not observed (the start is path.positions[0]);
// empty when every sample is.
std::optional<double> firstUnobservedArcLength(const SampledPath& path, const mapping::OccupancyGrid& grid,
                                               const ObservedSpaceConfig& config);

// Whether a trajectory being flown stays observed from time `from` (s on the spline; the start
// exempted is its position then) to its end, sampled at most `spacing` metres apart: the safety
// check of the trajectory against a newer map.
bool remainsObserved(const UniformBspline& trajectory, double from, const mapping::OccupancyGrid& grid,
                     const ObservedSpaceConfig& config, double spacing);

}  // namespace active_hpe::planning
