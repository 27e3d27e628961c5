#pragma once
// OctoMap files (.bt, binary: each leaf free or occupied) in and out of an OccupancyGrid: saving the
// mapped window, loading a prior map (the simulator's worlds are .bt files too).
//
// OctoMap keys and grid cells share their boundaries (multiples of the resolution), so at equal
// resolutions a leaf is exactly one cell. A coarser leaf (a pruned block) covers every grid cell
// whose centre lies inside it; with a finer tree an occupied leaf makes its whole grid cell occupied.

#include <octomap/OcTree.h>

#include <cstddef>
#include <memory>
#include <string>

#include "active_hpe/mapping/occupancy_grid.h"

namespace active_hpe::mapping {

// The known cells of the grid's window, at the grid's resolution and with its occupancy
// probabilities. Throws std::runtime_error if the file cannot be written.
void saveOctomap(const OccupancyGrid& grid, const std::string& path);

// The map of a whole flight: keeps the known cells a moving window forgets, so that saving writes
// everything seen, not only the current window.
class OctomapAccumulator {
 public:
  explicit OctomapAccumulator(double resolution);

  // Call right before grid->moveWindowTo(centre).
  void rememberCellsLeaving(const OccupancyGrid& grid, const Eigen::Vector3d& centre);
  // The remembered cells and the grid's current window (which wins where both know a cell).
  // Throws std::runtime_error if the file cannot be written.
  void save(const OccupancyGrid& grid, const std::string& path) const;
  std::size_t rememberedLeaves() const { return tree_.getNumLeafNodes(); }

 private:
  octomap::OcTree tree_;
};

// Reads a .bt file; throws std::runtime_error if it cannot be read.
std::unique_ptr<octomap::OcTree> readOctomap(const std::string& path);

// Writes the tree's leaves that overlap the grid's window into it (free leaves first, so an
// occupied leaf wins a cell both touch); returns the number of cells set. Cells the tree does not
// know are left as they are, and so are known cells unless overwrite_known: call again after
// moving the window to fill the cells that entered without undoing what the sensor saw since.
std::size_t insertOctree(const octomap::OcTree& tree, OccupancyGrid* grid, bool overwrite_known = true);

}  // namespace active_hpe::mapping
