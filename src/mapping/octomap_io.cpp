#include "active_hpe/mapping/octomap_io.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

namespace active_hpe::mapping {

namespace {

// Sets the node of a cell centre to the cell's occupancy (as log-odds), whatever it held before.
void setCell(const Eigen::Vector3d& centre, double probability, octomap::OcTree* tree) {
  tree->setNodeValue(octomap::point3d(float(centre.x()), float(centre.y()), float(centre.z())),
                     float(std::log(probability / (1.0 - probability))), true);
}

void writeWindow(const OccupancyGrid& grid, const std::string& path, octomap::OcTree* tree) {
  // .bt stores each leaf as free or occupied: decide that as the grid does.
  tree->setOccupancyThres(grid.config().occupancy_threshold);
  const Eigen::Vector3i lo = grid.windowOrigin(), hi = lo + grid.windowCells();
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) {
        const Eigen::Vector3d c = grid.cellCentre(Eigen::Vector3i(x, y, z));
        if (const std::optional<double> p = grid.occupancyProbability(c)) setCell(c, *p, tree);
      }
  tree->updateInnerOccupancy();
  if (!tree->writeBinary(path)) throw std::runtime_error("cannot write OctoMap file '" + path + "'");
}

}  // namespace

void saveOctomap(const OccupancyGrid& grid, const std::string& path) {
  octomap::OcTree tree(grid.resolution());
  writeWindow(grid, path, &tree);
}

OctomapAccumulator::OctomapAccumulator(double resolution) : tree_(resolution) {}

void OctomapAccumulator::rememberCellsLeaving(const OccupancyGrid& grid, const Eigen::Vector3d& centre) {
  grid.forEachKnownCellLeaving(centre, [&](const Eigen::Vector3i& g, double probability) {
    setCell(grid.cellCentre(g), probability, &tree_);
  });
}

void OctomapAccumulator::save(const OccupancyGrid& grid, const std::string& path) const {
  octomap::OcTree tree(tree_);
  writeWindow(grid, path, &tree);
}

std::unique_ptr<octomap::OcTree> readOctomap(const std::string& path) {
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  if (!tree->readBinary(path)) throw std::runtime_error("cannot read OctoMap file '" + path + "'");
  return tree;
}

std::size_t insertOctree(const octomap::OcTree& tree, OccupancyGrid* grid, bool overwrite_known) {
  const Eigen::Vector3d window_lo = grid->windowMinCorner(), window_hi = grid->windowMaxCorner();
  const double res = grid->resolution();
  const octomap::point3d bbx_min(float(window_lo.x()), float(window_lo.y()), float(window_lo.z()));
  const octomap::point3d bbx_max(float(window_hi.x()), float(window_hi.y()), float(window_hi.z()));
  // Cells known before this call (not those the free pass sets, which the occupied pass may win).
  std::vector<std::uint8_t> known_before;
  if (!overwrite_known) grid->copyKnown(&known_before);
  std::size_t cells_set = 0;
  for (const bool occupied_pass : {false, true}) {
    for (auto it = tree.begin_leafs_bbx(bbx_min, bbx_max), end = tree.end_leafs_bbx(); it != end; ++it) {
      if (tree.isNodeOccupied(*it) != occupied_pass) continue;
      const Eigen::Vector3d centre(it.getX(), it.getY(), it.getZ());
      const double half = 0.5 * it.getSize();
      auto set = [&](const Eigen::Vector3d& p) {
        if (!grid->inWindow(p)) return;
        if (!overwrite_known && known_before[grid->windowOrderIndex(grid->globalIndex(p))]) return;
        occupied_pass ? grid->setOccupied(p) : grid->setFree(p);
        ++cells_set;
      };
      if (it.getSize() <= res * (1.0 + 1e-6)) {
        set(centre);
        continue;
      }
      // Grid cells whose centres lie inside the leaf's cube.
      const Eigen::Vector3i first = ((centre.array() - half) / res - 0.5).ceil().cast<int>();
      const Eigen::Vector3i last = ((centre.array() + half) / res - 1.5).ceil().cast<int>();
      for (int x = first.x(); x <= last.x(); ++x)
        for (int y = first.y(); y <= last.y(); ++y)
          for (int z = first.z(); z <= last.z(); ++z) set(grid->cellCentre(Eigen::Vector3i(x, y, z)));
    }
  }
  return cells_set;
}

}  // namespace active_hpe::mapping
