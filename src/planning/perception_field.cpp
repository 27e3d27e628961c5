#include "active_hpe/planning/perception_field.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace active_hpe::planning {
namespace {

// Unit vector at a world yaw and an elevation above the horizontal.
Eigen::Vector3d unitDirection(double azimuth, double elevation) {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

}  // namespace

void PerceptionFieldConfig::validate() const {
  if (!(min_distance > 0.0))
    throw std::invalid_argument("PerceptionFieldConfig.min_distance must be > 0, got " + std::to_string(min_distance));
  if (!(max_distance >= min_distance))
    throw std::invalid_argument("PerceptionFieldConfig.max_distance must be >= min_distance, got " +
                                std::to_string(max_distance));
  if (!(band_weight >= 0.0))
    throw std::invalid_argument("PerceptionFieldConfig.band_weight must be >= 0, got " + std::to_string(band_weight));
}

PerceptionField::PerceptionField(int num_azimuth, std::vector<double> elevations, std::vector<float> errors,
                                 const Eigen::Vector3d& centre, double camera_bearing,
                                 const PerceptionFieldConfig& config)
    : num_azimuth_(num_azimuth),
      elevations_(std::move(elevations)),
      errors_(std::move(errors)),
      centre_(centre),
      camera_bearing_(camera_bearing),
      config_(config) {
  config_.validate();
  if (num_azimuth_ < 1) throw std::invalid_argument("PerceptionField: num_azimuth must be >= 1");
  if (elevations_.empty() || !std::is_sorted(elevations_.begin(), elevations_.end()) ||
      std::adjacent_find(elevations_.begin(), elevations_.end()) != elevations_.end())
    throw std::invalid_argument("PerceptionField: elevations must be non-empty and strictly ascending");
  if (errors_.size() != static_cast<size_t>(num_azimuth_) * elevations_.size())
    throw std::invalid_argument("PerceptionField: expected " + std::to_string(num_azimuth_ * elevations_.size()) +
                                " errors, got " + std::to_string(errors_.size()));
  for (float e : errors_)
    if (!std::isfinite(e)) throw std::invalid_argument("PerceptionField: errors must be finite");
  if (!centre_.allFinite() || !std::isfinite(camera_bearing_))
    throw std::invalid_argument("PerceptionField: centre and camera bearing must be finite");
}

double PerceptionField::azimuthStep() const { return 2.0 * M_PI / num_azimuth_; }

double PerceptionField::worldAzimuth(int azimuth_column) const { return camera_bearing_ + azimuth_column * azimuthStep(); }

int PerceptionField::nearestColumn(double world_azimuth) const {
  const int column = static_cast<int>(std::lround((world_azimuth - camera_bearing_) / azimuthStep()));
  return ((column % num_azimuth_) + num_azimuth_) % num_azimuth_;
}

Eigen::Vector3d PerceptionField::cellDirection(int cell) const {
  return unitDirection(worldAzimuth(azimuthColumn(cell)), elevations_[elevationRow(cell)]);
}

Eigen::Vector3d PerceptionField::viewpoint(int cell, double distance) const {
  return centre_ + distance * cellDirection(cell);
}

Eigen::Vector3d PerceptionField::viewpointAt(double world_azimuth, int elevation_row, double distance) const {
  return centre_ + distance * unitDirection(world_azimuth, elevations_[elevation_row]);
}

double PerceptionField::bandPenalty(double range, double* derivative) const {
  double excess = 0.0, edge = 1.0;
  if (range < config_.min_distance) {
    edge = config_.min_distance;
    excess = range - edge;
  } else if (range > config_.max_distance) {
    edge = config_.max_distance;
    excess = range - edge;
  }
  if (derivative) *derivative = 2.0 * config_.band_weight * excess / (edge * edge);
  return config_.band_weight * excess * excess / (edge * edge);
}

double PerceptionField::errorAt(double relative_azimuth, double elevation, double* d_azimuth, double* d_elevation) const {
  // Azimuth: periodic, linear between neighbouring columns.
  const double u = relative_azimuth / azimuthStep();
  const double u_floor = std::floor(u);
  const double fu = u - u_floor;
  const int a0 = ((static_cast<int>(u_floor) % num_azimuth_) + num_azimuth_) % num_azimuth_;
  const int a1 = (a0 + 1) % num_azimuth_;
  // Elevation: linear between rows, constant beyond the first and last row.
  const int rows = numElevation();
  int e0 = 0, e1 = 0;
  double fv = 0.0, dv_delevation = 0.0;
  if (rows > 1 && elevation > elevations_.front() && elevation < elevations_.back()) {
    e1 = static_cast<int>(std::upper_bound(elevations_.begin(), elevations_.end(), elevation) - elevations_.begin());
    e0 = e1 - 1;
    const double span = elevations_[e1] - elevations_[e0];
    fv = (elevation - elevations_[e0]) / span;
    dv_delevation = 1.0 / span;
  } else if (rows > 1 && elevation >= elevations_.back()) {
    e0 = e1 = rows - 1;
  }
  const double c00 = errors_[cellIndex(a0, e0)], c10 = errors_[cellIndex(a1, e0)];
  const double c01 = errors_[cellIndex(a0, e1)], c11 = errors_[cellIndex(a1, e1)];
  const double low = c00 + fu * (c10 - c00), high = c01 + fu * (c11 - c01);
  if (d_azimuth) *d_azimuth = ((1.0 - fv) * (c10 - c00) + fv * (c11 - c01)) / azimuthStep();
  if (d_elevation) *d_elevation = (high - low) * dv_delevation;
  return low + fv * (high - low);
}

double PerceptionField::errorAtOffset(double world_azimuth, double horizontal, double dz) const {
  return errorAt(world_azimuth - camera_bearing_, std::atan2(dz, horizontal)) + bandPenalty(std::hypot(horizontal, dz));
}

double PerceptionField::error(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
  const Eigen::Vector3d d = x - centre_;
  const double horizontal_sq = d.x() * d.x() + d.y() * d.y();
  const double horizontal = std::sqrt(horizontal_sq);
  if (!gradient) return errorAtOffset(std::atan2(d.y(), d.x()), horizontal, d.z());
  const double range_sq = horizontal_sq + d.z() * d.z();
  const double azimuth = std::atan2(d.y(), d.x()) - camera_bearing_;
  const double elevation = std::atan2(d.z(), horizontal);
  double de_daz = 0.0, de_del = 0.0;
  const double range = std::sqrt(range_sq);
  double dband = 0.0;
  const double value = errorAt(azimuth, elevation, &de_daz, &de_del) + bandPenalty(range, &dband);
  if (gradient) {
    gradient->setZero();
    if (range > 1e-9) *gradient = dband * d / range;
    if (horizontal > 1e-9) {
      // d azimuth / d x = (-dy, dx, 0) / h^2;  d elevation / d x = (-dx dz / h, -dy dz / h, h) / r^2.
      const Eigen::Vector3d daz(-d.y() / horizontal_sq, d.x() / horizontal_sq, 0.0);
      const Eigen::Vector3d del(-d.x() * d.z() / (horizontal * range_sq), -d.y() * d.z() / (horizontal * range_sq),
                                horizontal / range_sq);
      *gradient += de_daz * daz + de_del * del;
    }
  }
  return value;
}

std::vector<int> PerceptionField::cellsByError() const {
  std::vector<int> cells(errors_.size());
  std::iota(cells.begin(), cells.end(), 0);
  std::stable_sort(cells.begin(), cells.end(), [this](int a, int b) { return errors_[a] < errors_[b]; });
  return cells;
}

}  // namespace active_hpe::planning
