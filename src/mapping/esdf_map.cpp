#include "active_hpe/mapping/esdf_map.h"

#include "active_hpe/common/trilinear.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "distance_transform.h"

namespace active_hpe::mapping {
namespace {

// One column of the field from its signed squared distances (+ free, - occupied): the table holds
// free cells at 2 s, occupied ones at 2 s + 1; kFarSquared is clamped to its last entry. Vectorises
// in the AVX2 clone (the table lookups stay one load per lane).
__attribute__((target_clones("avx2", "default"))) void combineColumn(const std::int32_t* __restrict signed_squared,
                                                                      int nz, const float* __restrict table, int last,
                                                                      float* __restrict out) {
  for (int z = 0; z < nz; ++z) {
    const std::int32_t v = signed_squared[z];
    out[z] = table[2 * std::min(v < 0 ? -v : v, last) + (v < 0)];
  }
}

}  // namespace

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
  std::vector<std::uint8_t>& occupancy = *occupancy_;
  grid.copyOccupancy(config_.unknown_as_occupied, &occupancy);
  distances_.resize(occupancy.size());
  if (std::find(occupancy.begin(), occupancy.end(), 1) == occupancy.end()) {
    std::fill(distances_.begin(), distances_.end(), static_cast<float>(config_.max_distance));
    return;
  }
  if (!*transform_) *transform_ = std::make_shared<detail::SquaredDistanceTransform>();
  detail::SquaredDistanceTransform& transform = **transform_;

  // Working layout: z padded to whole blocks of lanes; the padding holds 0 (a constant lane is final
  // and never raises its block's bound).
  const int padded_nz = (nz + detail::kLanes - 1) / detail::kLanes * detail::kLanes;
  const size_t padded_plane = static_cast<size_t>(ny) * padded_nz;
  std::vector<std::int32_t>& signed_squared = *signed_squared_;
  signed_squared.resize(nx * padded_plane);
  // z and y per x-plane, while the plane is in cache; then x, combined into distances tile by tile.
  for (int x = 0; x < nx; ++x) {
    std::int32_t* plane = signed_squared.data() + x * padded_plane;
    detail::transformZ(occupancy.data() + static_cast<size_t>(x) * ny * nz, ny, nz, padded_nz, plane);
    transform.transformAxis(plane, ny, padded_nz);
  }
  const int max_squared = (nx - 1) * (nx - 1) + (ny - 1) * (ny - 1) + (nz - 1) * (nz - 1);
  const float* table = distanceTable(max_squared).values.data();
  transform.finishAxis(
      signed_squared.data(), nx, padded_plane, padded_nz, [&](size_t first, size_t width, const std::int32_t* tile) {
        const int first_y = static_cast<int>(first / padded_nz);
        for (int x = 0; x < nx; ++x)
          for (int y = first_y; y < first_y + static_cast<int>(width / padded_nz); ++y) {
            const size_t cell = (static_cast<size_t>(x) * ny + y) * nz;
            const size_t lane = x * width + static_cast<size_t>(y - first_y) * padded_nz;
            combineColumn(tile + lane, nz, table, max_squared + 1, distances_.data() + cell);
          }
      });
}

const EsdfMap::DistanceTable& EsdfMap::distanceTable(int max_squared) {
  DistanceTable& table = *distance_table_;
  if (table.max_squared == max_squared && table.resolution == resolution_ && table.max_distance == config_.max_distance)
    return table;
  table.max_squared = max_squared;
  table.resolution = resolution_;
  table.max_distance = config_.max_distance;
  table.values.resize(2 * (static_cast<size_t>(max_squared) + 2));
  const float res = static_cast<float>(resolution_), max_distance = static_cast<float>(config_.max_distance);
  for (int s = 0; s <= max_squared + 1; ++s) {
    // Free: the distance to the nearest occupied centre; occupied: -(to the nearest free one - res).
    const float cells = std::sqrt(static_cast<float>(s <= max_squared ? s : detail::kFarSquared));
    table.values[2 * s] = std::clamp(cells * res, -max_distance, max_distance);
    table.values[2 * s + 1] = std::clamp((1.0f - cells) * res, -max_distance, max_distance);
  }
  return table;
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
  const VoxelBox box{resolution_, window_origin_, window_cells_};
  return interpolateTrilinear(box, p, [this](int x, int y, int z) { return at(x, y, z); }, gradient);
}

}  // namespace active_hpe::mapping
