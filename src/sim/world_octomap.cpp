#include "active_hpe/sim/world_octomap.h"

#include <stdexcept>
#include <string>

namespace active_hpe::sim {
namespace {

// Marks every voxel of the box [low, high] whose centre is within half a voxel of the obstacle.
template <typename Obstacle>
void fillObstacle(octomap::OcTree& tree, const Obstacle& obstacle, const Eigen::Vector3d& low,
                  const Eigen::Vector3d& high) {
  const double half_voxel = 0.5 * tree.getResolution();
  octomap::OcTreeKey low_key, high_key;
  if (!tree.coordToKeyChecked(low.x(), low.y(), low.z(), low_key) ||
      !tree.coordToKeyChecked(high.x(), high.y(), high.z(), high_key)) {
    throw std::invalid_argument("buildOctree: an obstacle lies outside the OctoMap's range");
  }
  const float occupied = tree.getClampingThresMaxLog();
  octomap::OcTreeKey key;
  for (unsigned x = low_key[0]; x <= high_key[0]; ++x) {
    for (unsigned y = low_key[1]; y <= high_key[1]; ++y) {
      for (unsigned z = low_key[2]; z <= high_key[2]; ++z) {
        key = octomap::OcTreeKey(x, y, z);
        const octomap::point3d centre = tree.keyToCoord(key);
        if (signedDistance(obstacle, Eigen::Vector3d(centre.x(), centre.y(), centre.z())) <= half_voxel) {
          tree.setNodeValue(key, occupied, /*lazy_eval=*/true);
        }
      }
    }
  }
}

}  // namespace

std::unique_ptr<octomap::OcTree> buildOctree(const ForestWorld& world, double resolution) {
  if (!(resolution > 0.0)) {
    throw std::invalid_argument("buildOctree: resolution must be > 0, got " + std::to_string(resolution));
  }
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  const double margin = 0.5 * resolution;
  for (const Trunk& t : world.trunks()) {
    const Eigen::Vector3d extent(t.radius + margin, t.radius + margin, 0.0);
    fillObstacle(*tree, t, Eigen::Vector3d(t.center.x(), t.center.y(), -margin) - extent,
                 Eigen::Vector3d(t.center.x(), t.center.y(), t.height + margin) + extent);
  }
  for (const Canopy& c : world.canopies()) {
    const Eigen::Vector3d extent = Eigen::Vector3d::Constant(c.radius + margin);
    fillObstacle(*tree, c, c.center - extent, c.center + extent);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

}  // namespace active_hpe::sim
