#pragma once
// A trajectory as the planner hands it to the trajectory server: position (and optionally yaw and
// gimbal pitch) uniform B-splines whose parameter 0 is at start_time.

#include <cstdint>
#include <optional>

#include "active_hpe/planning/uniform_bspline.h"

namespace active_hpe::planning {

struct Trajectory {
  int64_t id = 0;
  double start_time = 0.0;  // s
  UniformBspline position;
  std::optional<UniformBspline> yaw;    // 1-D, rad; empty: keep the current yaw
  std::optional<UniformBspline> pitch;  // 1-D, rad positive down; empty: the gimbal tracks by itself
};

}  // namespace active_hpe::planning
