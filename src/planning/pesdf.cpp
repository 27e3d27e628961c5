#include "active_hpe/planning/pesdf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_hpe/planning/margin_penalty.h"

namespace active_hpe::planning {

void PEsdfConfig::validate() const {
  if (!(lambda >= 0.0 && lambda <= 1.0))
    throw std::invalid_argument("PEsdfConfig.lambda must be in [0, 1], got " + std::to_string(lambda));
  if (!(rho > 0.0)) throw std::invalid_argument("PEsdfConfig.rho must be > 0, got " + std::to_string(rho));
}

double mergePerceptionAndDistance(double e, double d, const PEsdfConfig& config, double* d_error, double* d_distance) {
  const double rho = config.rho;
  // sat(d) = rho for d >= rho; rho - (rho - d)^2 / (2 rho) on [0, rho]; rho / 2 + d below 0 (C1).
  double saturated, slope;
  if (d >= rho) {
    saturated = rho;
    slope = 0.0;
  } else if (d >= 0.0) {
    saturated = rho - (rho - d) * (rho - d) / (2.0 * rho);
    slope = (rho - d) / rho;
  } else {
    saturated = 0.5 * rho + d;
    slope = 1.0;
  }
  if (d_error) *d_error = -config.lambda * rho;
  if (d_distance) *d_distance = (1.0 - config.lambda) * slope;
  return config.lambda * rho * (1.0 - e) + (1.0 - config.lambda) * saturated;
}

PEsdf::PEsdf(const PEsdfConfig& config) : config_(config) { config_.validate(); }

void PEsdf::rebuild(const mapping::EsdfMap& esdf, const PerceptionField& field) {
  const double reach = field.config().max_distance + config_.rho;
  Eigen::Vector3i lo = esdf.windowOrigin(), hi = esdf.windowOrigin() + esdf.windowCells();
  for (int a = 0; a < 2; ++a) {
    lo[a] = std::max(lo[a], static_cast<int>(std::floor((field.centre()[a] - reach) / esdf.resolution())));
    hi[a] = std::min(hi[a], static_cast<int>(std::ceil((field.centre()[a] + reach) / esdf.resolution())));
    if (hi[a] - lo[a] < 2) {  // the field's centre far outside the window: its nearest edge
      lo[a] = std::clamp(lo[a], esdf.windowOrigin()[a], esdf.windowOrigin()[a] + esdf.windowCells()[a] - 2);
      hi[a] = lo[a] + 2;
    }
  }
  box_ = VoxelBox{esdf.resolution(), lo, hi - lo};
  esdf_ = &esdf;
  field_ = field;
  const size_t cells = static_cast<size_t>(box_.cells.prod());
  if (values_.size() != cells) {
    values_.assign(cells, 0.0f);
    stamps_.assign(cells, 0);
  }
  if (++generation_ == 0) {  // wrapped: forget every stamp for real once every 2^32 rebuilds
    std::fill(stamps_.begin(), stamps_.end(), 0);
    generation_ = 1;
  }
  computed_cells_ = 0;
}

float PEsdf::cellValue(int x, int y, int z) const {
  const size_t index = box_.index(x, y, z);
  if (stamps_[index] == generation_) return values_[index];
  const Eigen::Vector3d offset = box_.cellCentre(x, y, z) - field_->centre();
  const double distance = esdf_->cellDistance(box_.origin + Eigen::Vector3i(x, y, z));
  const double error = field_->errorAtOffset(std::atan2(offset.y(), offset.x()), offset.head<2>().norm(), offset.z());
  values_[index] = static_cast<float>(mergePerceptionAndDistance(error, distance, config_, nullptr, nullptr));
  stamps_[index] = generation_;
  ++computed_cells_;
  return values_[index];
}

double PEsdf::valueWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  if (!field_ || !p.allFinite()) {
    if (gradient) gradient->setZero();
    return config_.rho;
  }
  return interpolateTrilinear(box_, p, [this](int x, int y, int z) { return cellValue(x, y, z); }, gradient);
}

double PoseCost::valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  Eigen::Vector3d xi_gradient;
  const double xi = pesdf_.valueWithGradient(p, &xi_gradient);
  double dc_dxi = 0.0;
  const double cost = marginPenalty(xi, pesdf_.config().rho, &dc_dxi);
  if (gradient) *gradient = dc_dxi * xi_gradient;
  return cost;
}

}  // namespace active_hpe::planning
