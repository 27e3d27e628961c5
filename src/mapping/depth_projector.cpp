#include "active_hpe/mapping/depth_projector.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace active_hpe::mapping {
namespace {

template <typename Pixel>
double depthInMetres(Pixel value);
template <>
double depthInMetres<float>(float value) {
  return value;
}
template <>
double depthInMetres<std::uint16_t>(std::uint16_t value) {
  return value * 1e-3;
}

template <typename Pixel>
void projectPixels(const cv::Mat& depth, const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera,
                   const DepthProjectorConfig& config, ProjectedDepth* out) {
  const Eigen::Matrix3d R = T_world_camera.linear();
  const Eigen::Vector3d t = T_world_camera.translation();
  std::vector<Eigen::Vector3d> no_return_ends;
  int used = 0, returns = 0;
  for (int v = 0; v < depth.rows; v += config.skip_pixel) {
    const Pixel* row = depth.ptr<Pixel>(v);
    for (int u = 0; u < depth.cols; u += config.skip_pixel) {
      const double z = depthInMetres<Pixel>(row[u]);
      if (std::isnan(z) || z < 0.0) continue;  // invalid: says nothing
      ++used;
      const Eigen::Vector3d ray = camera.rayThroughPixel(u, v);  // z = 1
      const double range_per_metre_depth = ray.norm();
      const auto rayEnd = [&] { return Eigen::Vector3d(R * (ray * (config.max_range / range_per_metre_depth)) + t); };
      if (z == 0.0 || std::isinf(z)) {
        if (config.clear_no_return) no_return_ends.push_back(rayEnd());
        continue;
      }
      ++returns;
      if (z * range_per_metre_depth > config.max_range) {
        out->free_ray_ends.push_back(rayEnd());
      } else if (z * range_per_metre_depth >= config.min_range) {
        out->hits.push_back(R * (ray * z) + t);
      }
    }
  }
  if (used > 0 && returns >= config.min_return_fraction * used)
    out->free_ray_ends.insert(out->free_ray_ends.end(), no_return_ends.begin(), no_return_ends.end());
}

}  // namespace

void DepthProjectorConfig::validate() const {
  if (skip_pixel < 1) throw std::invalid_argument("DepthProjectorConfig.skip_pixel must be >= 1, got " + std::to_string(skip_pixel));
  if (!(min_range >= 0.0))
    throw std::invalid_argument("DepthProjectorConfig.min_range must be >= 0, got " + std::to_string(min_range));
  if (!(min_return_fraction >= 0.0 && min_return_fraction <= 1.0))
    throw std::invalid_argument("DepthProjectorConfig.min_return_fraction must be in [0, 1], got " +
                                std::to_string(min_return_fraction));
  if (!(max_range > min_range && std::isfinite(max_range)))
    throw std::invalid_argument("DepthProjectorConfig.max_range must be finite and > min_range, got " +
                                std::to_string(max_range));
}

DepthProjector::DepthProjector(const DepthProjectorConfig& config) : config_(config) { config_.validate(); }

void DepthProjector::project(const cv::Mat& depth, const PinholeCamera& camera,
                             const Eigen::Isometry3d& T_world_camera, ProjectedDepth* out) const {
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw std::invalid_argument("depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                                " but the camera is " + std::to_string(camera.width) + "x" +
                                std::to_string(camera.height));
  out->hits.clear();
  out->free_ray_ends.clear();
  if (depth.type() == CV_32FC1) {
    projectPixels<float>(depth, camera, T_world_camera, config_, out);
  } else if (depth.type() == CV_16UC1) {
    projectPixels<std::uint16_t>(depth, camera, T_world_camera, config_, out);
  } else {
    throw std::invalid_argument("depth image must be 16UC1 (mm) or 32FC1 (m), got OpenCV type " +
                                std::to_string(depth.type()));
  }
}

}  // namespace active_hpe::mapping
