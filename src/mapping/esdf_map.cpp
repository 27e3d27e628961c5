#include "active_hpe/mapping/esdf_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "distance_transform.h"

namespace active_hpe::mapping {

void EsdfConfig::validate() const {
  if (!(max_distance > 0.0 && std::isfinite(max_distance)))
    throw std::invalid_argument("EsdfConfig.max_distance must be finite and > 0, got " + std::to_string(max_distance));
}

EsdfMap::EsdfMap(const EsdfConfig& config) : config_(config) { config_.validate(); }

void EsdfMap::update(const OccupancyGrid& grid) {
  resolution_ = grid.resolution();
  window_origin_ = grid.windowOrigin();
  window_cells_ = grid.windowCells();
  const int nx = window_cells_.x(), ny = window_cells_.y(), nz = window_cells_.z();
  const size_t plane_size = static_cast<size_t>(ny) * nz;
  if (!*transform_) *transform_ = std::make_shared<detail::SquaredDistanceTransform>();
  detail::SquaredDistanceTransform& transform = **transform_;

  std::vector<std::uint8_t>& occupancy = *occupancy_;
  grid.copyOccupancy(config_.unknown_as_occupied, &occupancy);
  distances_.resize(occupancy.size());
  const float max_distance = static_cast<float>(config_.max_distance);
  if (std::find(occupancy.begin(), occupancy.end(), 1) == occupancy.end()) {
    std::fill(distances_.begin(), distances_.end(), max_distance);
    return;
  }
  std::vector<std::int32_t>& squared_to_occupied = *squared_to_occupied_;
  std::vector<std::int32_t>& squared_to_free = *squared_to_free_;
  squared_to_occupied.resize(occupancy.size());
  squared_to_free.resize(occupancy.size());
  for (auto [squared, target] : {std::pair{squared_to_occupied.data(), std::uint8_t{1}},
                                 std::pair{squared_to_free.data(), std::uint8_t{0}}}) {
    // z and y per x-plane, while the plane is in cache; then x.
    for (int x = 0; x < nx; ++x) {
      std::int32_t* plane = squared + x * plane_size;
      detail::SquaredDistanceTransform::transformZ(occupancy.data() + x * plane_size, target, ny, nz, plane);
      for (int z = 0; z < nz; z += detail::kLanes)
        transform.transformLanes(plane + z, ny, nz, std::min(detail::kLanes, nz - z));
    }
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; z += detail::kLanes)
        transform.transformLanes(squared + static_cast<size_t>(y) * nz + z, nx, plane_size,
                                 std::min(detail::kLanes, nz - z));
  }
  const float res = static_cast<float>(resolution_);
  for (size_t i = 0; i < distances_.size(); ++i) {
    const float d = occupancy[i] ? -(std::sqrt(float(squared_to_free[i])) - 1.0f) * res
                                 : std::sqrt(float(squared_to_occupied[i])) * res;
    distances_[i] = std::clamp(d, -max_distance, max_distance);
  }
}

double EsdfMap::cellDistance(const Eigen::Vector3i& global_index) const {
  if (distances_.empty()) return config_.max_distance;
  const Eigen::Vector3i w = (global_index - window_origin_).cwiseMax(0).cwiseMin(window_cells_ - Eigen::Vector3i::Ones());
  return at(w.x(), w.y(), w.z());
}

double EsdfMap::distance(const Eigen::Vector3d& p) const { return interpolate(p, nullptr); }

double EsdfMap::distanceWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  Eigen::Vector3d g;
  const double d = interpolate(p, &g);
  if (gradient) *gradient = g;
  return d;
}

double EsdfMap::interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  if (distances_.empty() || !p.allFinite()) {
    if (gradient) gradient->setZero();
    return config_.max_distance;
  }
  // Continuous index relative to the first cell centre; clamped into the window.
  Eigen::Vector3d c = p / resolution_ - window_origin_.cast<double>() - Eigen::Vector3d::Constant(0.5);
  Eigen::Vector3i i0;
  Eigen::Vector3d f;
  Eigen::Vector3d inside = Eigen::Vector3d::Ones();  // 0 where the query was clamped: no slope there
  for (int a = 0; a < 3; ++a) {
    const double hi = window_cells_[a] - 1;
    if (c[a] < 0.0 || c[a] > hi) inside[a] = 0.0;
    c[a] = std::clamp(c[a], 0.0, hi);
    i0[a] = std::min(static_cast<int>(std::floor(c[a])), window_cells_[a] - 2);
    f[a] = c[a] - i0[a];
  }
  double v[2][2][2];
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz) v[dx][dy][dz] = at(i0.x() + dx, i0.y() + dy, i0.z() + dz);
  // Interpolate along z, then y, then x.
  double vz[2][2];
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy) vz[dx][dy] = v[dx][dy][0] * (1 - f.z()) + v[dx][dy][1] * f.z();
  const double vy0 = vz[0][0] * (1 - f.y()) + vz[0][1] * f.y();
  const double vy1 = vz[1][0] * (1 - f.y()) + vz[1][1] * f.y();
  const double d = vy0 * (1 - f.x()) + vy1 * f.x();
  if (gradient) {
    const double dz00 = v[0][0][1] - v[0][0][0], dz01 = v[0][1][1] - v[0][1][0];
    const double dz10 = v[1][0][1] - v[1][0][0], dz11 = v[1][1][1] - v[1][1][0];
    const double gz = (1 - f.x()) * ((1 - f.y()) * dz00 + f.y() * dz01) + f.x() * ((1 - f.y()) * dz10 + f.y() * dz11);
    const double gy = (1 - f.x()) * (vz[0][1] - vz[0][0]) + f.x() * (vz[1][1] - vz[1][0]);
    const double gx = vy1 - vy0;
    *gradient = Eigen::Vector3d(gx, gy, gz).cwiseProduct(inside) / resolution_;
  }
  return d;
}

}  // namespace active_hpe::mapping
