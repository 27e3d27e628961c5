#pragma once
// Depth image -> 3-D points in the world, ready for OccupancyGrid::integrate().
//
// Depth is along the optical z axis (sensor_msgs convention): 16UC1 in millimetres or 32FC1 in
// metres. Ranges are Euclidean distances from the camera centre. A pixel of depth 0 (a D435's "no
// data") or +Inf (REP 117's "nothing in range") is "no return"; NaN and negative depths are invalid and
// never used. A return beyond max_range is cut at max_range and only clears space.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <vector>

#include "active_hpe/common/pinhole_camera.h"

namespace active_hpe::mapping {

struct DepthProjectorConfig {
  int skip_pixel = 2;          // use every n-th pixel in u and v
  double min_range = 0.2;      // m: closer returns are dropped (propellers, noise)
  double max_range = 5.0;      // m
  // Rays that return nothing clear free space up to max_range, as EGO-Planner's and Fast-Planner's
  // maps treat a zero depth: in the open, the sky returns nothing and space at the camera's height is
  // otherwise never observed. A real sensor also returns nothing on black or shiny surfaces, so it is
  // off by default.
  bool clear_no_return = false;
  // A frame in which fewer than this share of the used pixels have a return clears nothing by its
  // no-return pixels: a blind or failing sensor (all zeros), not an empty world.
  double min_return_fraction = 0.1;

  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct ProjectedDepth {
  std::vector<Eigen::Vector3d> hits;           // world points of the returns
  std::vector<Eigen::Vector3d> free_ray_ends;  // world points at max_range of rays that saw nothing closer
};

class DepthProjector {
 public:
  explicit DepthProjector(const DepthProjectorConfig& config = {});

  const DepthProjectorConfig& config() const { return config_; }

  // Throws std::invalid_argument on an unsupported encoding or an image whose size differs from the
  // camera's. `out` is cleared first (its capacity is reused).
  void project(const cv::Mat& depth, const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera,
               ProjectedDepth* out) const;

 private:
  DepthProjectorConfig config_;
};

}  // namespace active_hpe::mapping
