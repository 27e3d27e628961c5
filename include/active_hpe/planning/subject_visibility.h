#pragma once
// Keeps the subject in sight along the whole trajectory, not only at the goal view: a cost on the
// vehicle's position at each time that grows as the straight line from there to the subject (where
// the subject will be then) passes closer than `margin` to an obstacle. A drone that only checks the
// line of sight at its goal flies its way round the person behind trunks; an occlusion cost of this
// kind is how Auto-Filmer and Elastic-Tracker keep a target visible.
//
// The line is sampled every `spacing` metres from `subject_clearance` off the subject (the person is
// in the map too) out to the vehicle; each sample adds the paper's c(d) on its obstacle distance times
// `spacing`, so the cost approximates an integral along the line whatever the sampling (the sample
// at the vehicle's end fades in over its interval, so the cost stays continuous as the line grows).
// The samples keep their distance from the subject: the cost changes as the line swings round the
// subject, not as the vehicle moves along it, so a trunk on the line does not draw the vehicle
// towards itself (the view past a trunk near the vehicle opens faster, but flying at it is no way
// to get there).

#include <Eigen/Core>

#include "active_hpe/planning/field_interfaces.h"

namespace active_hpe::planning {

struct SubjectVisibilityConfig {
  double margin = 0.5;             // m: obstacle distance below which a line of sight costs
  double spacing = 0.3;            // m between samples along the line
  double subject_clearance = 1.0;  // m short of the watched point where the line ends
  void validate() const;           // throws std::invalid_argument naming the bad field
};

class SubjectVisibility : public TimedFieldCost {
 public:
  // look_at: the watched point (the subject's centre) at time 0 of the trajectory, moving at
  // `velocity` until `horizon` (s), then held: a constant-velocity prediction trusted that far.
  SubjectVisibility(const DistanceField& distance, const Eigen::Vector3d& look_at, const Eigen::Vector3d& velocity,
                    double horizon, const SubjectVisibilityConfig& config = {});

  double valueAndGradient(double time, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override;
  // The smallest obstacle distance of the samples of the line of sight from p at `time`, +infinity
  // for a line too short to sample.
  double lineClearance(double time, const Eigen::Vector3d& p) const;
  Eigen::Vector3d lookAt(double time) const;

 private:
  const DistanceField& distance_;
  Eigen::Vector3d look_at_, velocity_;
  double horizon_;
  SubjectVisibilityConfig config_;
};

}  // namespace active_hpe::planning
