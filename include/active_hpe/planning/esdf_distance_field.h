#pragma once
// The mapping module's ESDF seen as the optimizer's DistanceField.

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/planning/field_interfaces.h"

namespace active_hpe::planning {

class EsdfDistanceField : public DistanceField {
 public:
  explicit EsdfDistanceField(const mapping::EsdfMap& esdf) : esdf_(esdf) {}
  double distanceWithGradient(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override {
    return esdf_.distanceWithGradient(p, gradient);
  }

 private:
  const mapping::EsdfMap& esdf_;
};

}  // namespace active_hpe::planning
