#pragma once
// The Pose-enhanced ESDF (the paper's P-ESDF) and the J_pose cost over it.
//
// P = lambda * E_drone + (1 - lambda) * ESDF (the paper's merge). The two terms have different
// units (an error in [0, 1] and metres), and the penalty c(Xi) = (Xi - rho)^2 / (2 rho) only acts
// where Xi <= rho, so both are brought onto [.., rho] metres before merging:
//   perception term  rho * (1 - E_drone(x))     rho for a perfect view, 0 for the worst one;
//   distance term    sat_rho(ESDF(x))           the ESDF saturated smoothly (C1) at rho.
// Xi = rho exactly where the view is perfect and the clearance is at least rho: there J_pose is
// zero; everywhere else it pulls towards better views and, near obstacles, away from them. Without
// the saturation, any point farther than rho from obstacles would have Xi > rho and no perception
// cost at all, since the ESDF grows without bound in free space.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include "active_hpe/common/trilinear.h"
#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/planning/field_interfaces.h"
#include "active_hpe/planning/perception_field.h"

namespace active_hpe::planning {

struct PEsdfConfig {
  double lambda = 0.5;  // weight of the perception term against the distance term, in [0, 1]
  double rho = 1.0;     // m: threshold of c(Xi), scale of the perception term and ESDF saturation
  void validate() const;  // throws std::invalid_argument naming the bad field
};

// The merged value at one point, from the view error e in [0, 1] and the signed distance d (m),
// with d Xi / d e and d Xi / d d.
double mergePerceptionAndDistance(double e, double d, const PEsdfConfig& config, double* d_error, double* d_distance);

class PEsdf {
 public:
  explicit PEsdf(const PEsdfConfig& config = {});

  const PEsdfConfig& config() const { return config_; }
  bool empty() const { return !field_; }

  // Xi over the cells of the ESDF's window that lie within the field's reach, max_distance + rho
  // horizontally from its centre: farther out the viewing band is far behind and the nearest value
  // stands in (a large mapping window costs no more). A cell's value is computed when first asked
  // for and kept until the next rebuild: the optimizer reads a few thousand cells along one
  // trajectory of the hundreds of thousands in the box, and the field changes with every frame.
  // `esdf` must outlive every query until the next rebuild; the field is copied.
  void rebuild(const mapping::EsdfMap& esdf, const PerceptionField& field);

  // Trilinear between cell centres; the nearest window value outside the window. Empty: rho, no slope.
  double value(const Eigen::Vector3d& p) const { return valueWithGradient(p, nullptr); }
  double valueWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;

  const VoxelBox& box() const { return box_; }
  // Cells computed since the last rebuild (for diagnostics and tests).
  int computedCells() const { return computed_cells_; }

 private:
  float cellValue(int x, int y, int z) const;

  PEsdfConfig config_;
  VoxelBox box_;
  const mapping::EsdfMap* esdf_ = nullptr;
  std::optional<PerceptionField> field_;
  // A cell holds a value of this rebuild when its stamp equals generation_ (no clearing between rebuilds).
  mutable std::vector<float> values_;
  mutable std::vector<std::uint32_t> stamps_;
  std::uint32_t generation_ = 0;
  mutable int computed_cells_ = 0;
};

// J_pose's summand: c(Xi(p)) with c the paper's penalty at threshold rho, as a pluggable field cost
// of the B-spline optimizer (which applies lambda_p as the term's weight).
class PoseCost : public FieldCost {
 public:
  explicit PoseCost(const PEsdf& pesdf) : pesdf_(pesdf) {}
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override;

 private:
  const PEsdf& pesdf_;
};

}  // namespace active_hpe::planning
