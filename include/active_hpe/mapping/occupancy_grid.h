#pragma once
// A log-odds occupancy grid over a local window that follows the vehicle (EGO-Planner's grid_map /
// Fast-Planner's sdf_map behaviour, without ROS).
//
// - Cells are axis-aligned cubes of `resolution`; global cell index g = floor(p / resolution), the
//   cell centre is (g + 0.5) * resolution.
// - The window holds window_cells() cells per axis starting at global index window_origin(). Storage
//   is a ring buffer (cell g lives at g mod window_cells per axis), so moving the window only
//   forgets the cells that leave it: memory is bounded whatever the size of the world.
// - integrate() raycasts (3-D DDA) from the sensor to the points: cells along a ray get one miss, the
//   end cell of a hit one hit, each cell at most one update per call (a hit wins over a miss).
//   Cells whose centres lie within sensor_clear_radius of the sensor get a miss too: the vehicle
//   carrying the sensor is there, so the space it flies through becomes known free (a camera
//   never sees its own surroundings behind and beside it).
// - Inflation is exact and incremental: each cell counts the occupied cells whose centres lie within
//   inflation_radius of its centre; a cell is "inflated occupied" when that count is non-zero.
// - Outside the window every cell is unknown, not occupied and not inflated.
//
// Not thread-safe; readers in other threads get an immutable copy through MapSnapshot.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "active_hpe/mapping/scratch_space.h"

namespace active_hpe::mapping {

struct OccupancyGridConfig {
  double resolution = 0.2;                        // m (the paper's)
  Eigen::Vector3d window_size{10.0, 10.0, 4.0};   // m per axis, centred on the vehicle (the paper's)
  double probability_hit = 0.70;                  // sensor model, as probabilities
  double probability_miss = 0.35;
  double clamp_min = 0.12;                        // log-odds clamped to these probabilities, so the
  double clamp_max = 0.97;                        //   map can change its mind in a few frames
  double occupancy_threshold = 0.80;              // occupied at or above this probability
  double inflation_radius = 0.3;                  // m, for planning (isInflatedOccupied)
  double sensor_clear_radius = 0.0;               // m around the sensor that integrate() marks free; 0: none
  // Cast one ray per end cell and scan (the first ray that ends there) instead of one per point
  // (voxblox's "merged" idea): a 640 x 480 image has tens of thousands of returns but only a few
  // thousand distinct end cells, and rays to neighbouring end cells still cross every cell of the
  // frustum between them. false: every ray is traced to its exact end point.
  bool merge_rays_by_end_cell = true;

  void validate() const;  // throws std::invalid_argument naming the bad field
};

class OccupancyGrid {
 public:
  explicit OccupancyGrid(const OccupancyGridConfig& config = {});

  const OccupancyGridConfig& config() const { return config_; }
  double resolution() const { return config_.resolution; }

  // Ring-buffer shift: the window is re-centred on `centre` (to the nearest cell); cells that leave
  // it are forgotten (unknown again), the others keep their state.
  void moveWindowTo(const Eigen::Vector3d& centre);
  // Calls visit(global index, occupancy probability) for every known cell that moveWindowTo(centre)
  // would forget, e.g. to keep them in a map of the whole flight (OctomapAccumulator).
  void forEachKnownCellLeaving(const Eigen::Vector3d& centre,
                               const std::function<void(const Eigen::Vector3i&, double)>& visit) const;

  // One scan from sensor_origin: `hits` are measured returns, `free_ray_ends` ends of rays that saw
  // nothing up to there (free space only). Rays are clipped to the window; a hit outside it only
  // clears free space. Non-finite points are skipped.
  void integrate(const Eigen::Vector3d& sensor_origin, const std::vector<Eigen::Vector3d>& hits,
                 const std::vector<Eigen::Vector3d>& free_ray_ends = {});

  // Prior knowledge (OctoMap load, tests): the cell containing p becomes certainly occupied / free.
  // No-ops outside the window.
  void setOccupied(const Eigen::Vector3d& p);
  void setFree(const Eigen::Vector3d& p);

  bool isOccupied(const Eigen::Vector3d& p) const;          // false outside the window
  bool isInflatedOccupied(const Eigen::Vector3d& p) const;  // false outside the window
  bool isUnknown(const Eigen::Vector3d& p) const;           // true outside the window
  // Observed and more likely free than occupied (log-odds below 0); false outside the window. A
  // cell between this and occupied has returns the misses have not outweighed yet.
  bool isObservedFree(const Eigen::Vector3d& p) const;
  bool inWindow(const Eigen::Vector3d& p) const;
  // Occupancy probability of the cell containing p; empty if unknown or outside the window.
  std::optional<double> occupancyProbability(const Eigen::Vector3d& p) const;

  // Cell geometry and index-based access (for the ESDF, I/O and visualisation).
  Eigen::Vector3i globalIndex(const Eigen::Vector3d& p) const;
  Eigen::Vector3d cellCentre(const Eigen::Vector3i& global_index) const;
  const Eigen::Vector3i& windowOrigin() const { return window_origin_; }  // global index of the min corner
  const Eigen::Vector3i& windowCells() const { return window_cells_; }
  Eigen::Vector3d windowMinCorner() const { return window_origin_.cast<double>() * config_.resolution; }
  Eigen::Vector3d windowMaxCorner() const {
    return (window_origin_ + window_cells_).cast<double>() * config_.resolution;
  }
  bool inWindowCell(const Eigen::Vector3i& global_index) const;
  bool isOccupiedCell(const Eigen::Vector3i& global_index) const;
  bool isInflatedOccupiedCell(const Eigen::Vector3i& global_index) const;
  bool isUnknownCell(const Eigen::Vector3i& global_index) const;

  // Binary occupancy of the whole window in window order: entry ((x * ny) + y) * nz + z for window
  // coordinates (x, y, z) = global index - windowOrigin(); 1 = occupied (or unknown, if asked).
  void copyOccupancy(bool unknown_as_occupied, std::vector<std::uint8_t>* occupancy) const;
  // Same order: 1 = known (observed or set), 0 = unknown.
  void copyKnown(std::vector<std::uint8_t>* known) const;
  // Index of a window cell (global index) in that order.
  int windowOrderIndex(const Eigen::Vector3i& global_index) const {
    const Eigen::Vector3i w = global_index - window_origin_;
    return (w.x() * window_cells_.y() + w.y()) * window_cells_.z() + w.z();
  }

 private:
  struct Scan {  // per-integrate() working memory
    std::vector<std::uint32_t> ray_stamp;  // scan number of the last ray through the cell
    std::vector<std::uint32_t> hit_stamp;  // scan number of the last hit in the cell
    std::vector<std::uint32_t> end_stamp;  // scan number of the last ray traced to end in the cell
    std::uint32_t number = 0;
    std::vector<int> hit_cells;   // storage indices, each once per scan
    std::vector<int> miss_cells;
  };

  int numCells() const { return window_cells_.prod(); }
  // Storage index of a window coordinate (0 <= w < window_cells per axis).
  int storageIndex(const Eigen::Vector3i& window_coordinate) const;
  Eigen::Vector3i windowCoordinateOfStorage(int storage_index) const;
  void startScan();
  void traceRay(const Eigen::Vector3d& sensor_origin, const Eigen::Vector3i& sensor_cell, bool sensor_inside,
                const Eigen::Vector3d& end, bool end_is_hit);
  // Adds a miss this scan for every window cell within sensor_clear_radius of the sensor.
  void clearAroundSensor(const Eigen::Vector3d& sensor_origin);
  // Queues a miss for a window cell in this scan (once per scan).
  void addMiss(int storage_index);
  void updateLogOdds(int storage_index, float delta);
  void setLogOdds(int storage_index, float value);
  // Adds `sign` to the inflation count of every window cell within the radius of this one.
  void spreadInflation(const Eigen::Vector3i& window_coordinate, int sign);
  // Writes keep(log_odds) of every window cell in window order.
  template <typename Keep>
  void copyInWindowOrder(Keep keep, std::vector<std::uint8_t>* out) const;

  OccupancyGridConfig config_;
  float log_odds_hit_, log_odds_miss_, log_odds_min_, log_odds_max_, log_odds_occupied_;
  std::vector<Eigen::Vector3i> inflation_offsets_;  // cells within the radius, (0,0,0) included
  int inflation_reach_ = 0;                          // max |offset| component

  Eigen::Vector3i window_cells_;
  Eigen::Vector3i window_origin_;
  Eigen::Vector3i ring_offset_;               // window_origin_ mod window_cells_ (>= 0)
  std::vector<float> log_odds_;               // kUnknown for never-observed cells
  std::vector<std::uint16_t> inflation_count_;
  ScratchSpace<Scan> scan_;
};

}  // namespace active_hpe::mapping
