#pragma once
// An exact signed Euclidean distance field over an OccupancyGrid's window (Fast-Planner's sdf_map
// convention, computed with an exact separable transform over the whole window, see
// src/mapping/distance_transform.h).
//
// At voxel centres: a free (or unknown) cell holds the distance to the nearest occupied cell centre
// (what DynamicEDT3D computes); an occupied cell holds -(distance to the nearest free cell centre -
// resolution), so the boundary layer of an obstacle is 0 and deeper cells are negative. Distances are
// clamped to [-max_distance, max_distance]. Between centres the field is trilinear; queries outside
// the window take the value at the nearest point of the window (the gradient is then zero across the
// border). Before the first update() the field is max_distance everywhere.
//
// Not thread-safe for update() against queries; readers in other threads get an immutable copy
// through MapSnapshot.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/mapping/scratch_space.h"

namespace active_hpe::mapping {

namespace detail {
class SquaredDistanceTransform;
}

struct EsdfConfig {
  bool unknown_as_occupied = false;  // true: never plan through unseen space
  double max_distance = 100.0;       // m: clamp, also the value where the window holds no obstacle

  void validate() const;  // throws std::invalid_argument naming the bad field
};

class EsdfMap {
 public:
  explicit EsdfMap(const EsdfConfig& config = {});

  const EsdfConfig& config() const { return config_; }

  // Recomputes the whole window of `grid` (its geometry may differ from the last call).
  void update(const OccupancyGrid& grid);

  double distance(const Eigen::Vector3d& p) const;  // metres, trilinear
  double distanceWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;

  // Value at the centre of a cell (global index, as OccupancyGrid::globalIndex); the nearest window
  // cell's value outside the window.
  double cellDistance(const Eigen::Vector3i& global_index) const;

  double resolution() const { return resolution_; }
  const Eigen::Vector3i& windowOrigin() const { return window_origin_; }
  const Eigen::Vector3i& windowCells() const { return window_cells_; }

 private:
  double interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;
  float at(int x, int y, int z) const {
    return distances_[(static_cast<size_t>(x) * window_cells_.y() + y) * window_cells_.z() + z];
  }

  EsdfConfig config_;
  double resolution_ = 1.0;
  Eigen::Vector3i window_origin_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i window_cells_ = Eigen::Vector3i::Zero();
  std::vector<float> distances_;  // window order, like OccupancyGrid::copyOccupancy
  ScratchSpace<std::vector<std::uint8_t>> occupancy_;
  // Signed squared distances in cells (see src/mapping/distance_transform.h), z padded.
  ScratchSpace<std::vector<std::int32_t>> signed_squared_;
  ScratchSpace<std::shared_ptr<detail::SquaredDistanceTransform>> transform_;

  // The clamped signed distance of every squared cell distance s <= max_squared (and of "none in the
  // window" at s = max_squared + 1), at 2 s for a free cell and 2 s + 1 for an occupied one: one
  // lookup per cell instead of a square root. Rebuilt when the window or the config changes.
  struct DistanceTable {
    int max_squared = -1;
    double resolution = 0.0, max_distance = 0.0;
    std::vector<float> values;
  };
  const DistanceTable& distanceTable(int max_squared);
  ScratchSpace<DistanceTable> distance_table_;
};

}  // namespace active_hpe::mapping
