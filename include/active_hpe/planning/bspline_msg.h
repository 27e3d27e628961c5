#pragma once
// Conversions between active_hpe/Bspline messages and Trajectory: the planner writes them, the
// trajectory server reads them.

#include <optional>
#include <string>

#include "active_hpe/Bspline.h"
#include "active_hpe/planning/trajectory.h"

namespace active_hpe::planning {

// Checks and converts a message; on malformed input (too few control points, a knot vector that
// is not uniform or does not match, non-finite values) returns nothing and says why in `reason`.
std::optional<Trajectory> trajectoryFromMsg(const active_hpe::Bspline& msg, std::string* reason);

active_hpe::Bspline trajectoryToMsg(const Trajectory& trajectory, const std::string& frame_id);

}  // namespace active_hpe::planning
