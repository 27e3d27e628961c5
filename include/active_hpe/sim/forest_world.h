#pragma once
// A forest of vertical cylinder trunks (and optional spherical canopies) standing on the ground plane
// z = 0: seeded generation, signed distance, ray casting and depth rendering. The true geometry that
// the simulator renders, that mapping benchmarks integrate and that planning checks collisions against.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "active_hpe/common/pinhole_camera.h"

namespace active_hpe::sim {

// A vertical cylinder from the ground (z = 0) up to `height`.
struct Trunk {
  Eigen::Vector2d center;
  double radius;
  double height;
};

// A sphere of foliage (usually at the top of a trunk).
struct Canopy {
  Eigen::Vector3d center;
  double radius;
};

struct ForestConfig {
  double size_x = 30.0, size_y = 30.0;  // m, centred on the origin
  double trunks_per_square_metre = 1.0 / 6.0;
  double min_radius = 0.15, max_radius = 0.3;  // m
  double min_height = 4.0, max_height = 8.0;   // m
  double clearing_radius = 2.0;  // m: no trunk surface (nor canopy) within this of the origin
  double min_trunk_gap = 0.3;    // m between two trunk surfaces, so the forest stays passable
  // A walking path for the person: no obstacle within path_half_width of the half-line from the
  // origin along path_heading (rad, ccw from +x); 0 = no path.
  double path_half_width = 0.0;
  double path_heading = 0.0;
  // Canopies: a sphere centred on a trunk's top, with this probability per trunk (0: bare trunks).
  double canopy_probability = 0.0;
  double min_canopy_radius = 1.0, max_canopy_radius = 2.0;  // m
  uint32_t seed = 0;

  void validate() const;
};

class ForestWorld {
 public:
  // Deterministic by seed on every platform: std::mt19937 with our own mapping to [0, 1).
  static ForestWorld generate(const ForestConfig& config);

  explicit ForestWorld(std::vector<Trunk> trunks);
  ForestWorld(std::vector<Trunk> trunks, std::vector<Canopy> canopies);

  const std::vector<Trunk>& trunks() const { return trunks_; }
  const std::vector<Canopy>& canopies() const { return canopies_; }

  // Signed distance to the nearest trunk or canopy surface, negative inside; +infinity in an empty
  // world. The ground is not an obstacle here (planners bound the height themselves).
  double distanceToObstacles(const Eigen::Vector3d& p) const;

  // Distance along unit_dir to the first trunk, canopy or ground plane (z = 0) hit within max_range;
  // 0 when the origin is inside an obstacle.
  std::optional<double> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                double max_range) const;

  // 32FC1 depth along the optical z axis (m), 0 = no return within max_range (also along z).
  cv::Mat renderDepth(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera,
                      double max_range) const;

 private:
  // A uniform 2-D grid over the obstacles' footprints: each cell lists every obstacle whose
  // footprint overlaps it, so queries only look at the few cells near a point or along a ray.
  struct Cell {
    std::vector<int> trunks;
    std::vector<int> canopies;
  };

  void buildBuckets();
  const Cell& cell(int ix, int iy) const { return cells_[static_cast<size_t>(iy) * nx_ + ix]; }
  double distanceToCell(const Cell& c, const Eigen::Vector3d& p) const;
  std::optional<double> firstHitInCell(const Cell& c, const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& unit_dir, double max_range) const;

  std::vector<Trunk> trunks_;
  std::vector<Canopy> canopies_;
  double max_footprint_radius_ = 0.0;
  double cell_size_ = 1.0;
  Eigen::Vector2d grid_origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<Cell> cells_;
};

// Signed distance from p to a trunk / canopy surface (negative inside).
double signedDistance(const Trunk& trunk, const Eigen::Vector3d& p);
double signedDistance(const Canopy& canopy, const Eigen::Vector3d& p);

// Ray parameter t >= 0 of the first surface hit within max_range; 0 when the origin is inside.
std::optional<double> intersectRay(const Trunk& trunk, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& unit_dir, double max_range);
std::optional<double> intersectRay(const Canopy& canopy, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& unit_dir, double max_range);

}  // namespace active_hpe::sim
