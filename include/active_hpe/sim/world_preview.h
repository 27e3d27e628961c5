#pragma once
// A top view of a world for a quick look: trunks, canopies, the person's clearing, path and start,
// the drone's start and a 5 m grid.

#include <opencv2/core.hpp>

#include "active_hpe/sim/world_description.h"

namespace active_hpe::sim {

// BGR8 image of the ground area (+1 m margin), +x to the right, +y up.
cv::Mat renderTopView(const WorldDescription& world, double pixels_per_metre = 20.0);

}  // namespace active_hpe::sim
