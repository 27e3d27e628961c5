#pragma once
// The OctoMap of a world's obstacles (the ground is left out: planners bound the height themselves).

#include <octomap/OcTree.h>

#include <memory>

#include "active_hpe/sim/forest_world.h"

namespace active_hpe::sim {

// A voxel is occupied when its centre lies within half a voxel of an obstacle (inside or out), so that
// trunks thinner than a voxel stay solid; every other voxel is unknown. Occupied nodes carry the
// clamping maximum and the tree is pruned. Throws std::invalid_argument for resolution <= 0.
std::unique_ptr<octomap::OcTree> buildOctree(const ForestWorld& world, double resolution);

}  // namespace active_hpe::sim
