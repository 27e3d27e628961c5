#pragma once
// Chooses where the drone should look at the subject from: the hemisphere cell with the lowest
// predicted error whose viewpoint is safe, has a clear line of sight to the subject and can be
// reached; else the next one, and so on. A viewpoint in space the camera has not observed is not
// refused: it is approached, and the trajectory planner flies only as far as it can stop before that
// space (observed_space.h). Refusing it would send the drone to the only views a camera aimed at the
// person has observed, those beyond the person, behind them. Hysteresis keeps the choice unless
// another valid view is clearly better, by more the farther round the subject it is, or the current
// one becomes invalid (the kept view turns with the subject's heading), and a fallback choice
// (made because better views were in collision or occluded) returns to the better view as soon as it
// is valid again. Every decision says why it was taken.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "active_hpe/mapping/esdf_map.h"
#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/perception_field.h"

namespace active_hpe::planning {

struct ViewpointSelectorConfig {
  double preferred_distance = 4.0;   // m from the subject's centre (inside the field's distance band)
  double look_at_height = 1.0;       // m above the subject's root: the field's centre (pelvis), where viewpoints aim
  std::vector<double> line_of_sight_heights{0.9, 1.6};  // m above the root: torso and head must be visible
  double subject_clearance = 0.6;    // m around the subject's points that the line of sight ignores (the person is mapped too)
  double collision_margin = 0.6;     // m: minimum ESDF distance at a viewpoint
  double min_height = 0.8;           // m: viewpoints lower than this are unreachable
  double max_height = 3.5;
  double switch_gain = 0.05;         // error a valid view must beat the current one by to take over
  // Error per radian of the turn round the subject from the current view to another: a view far
  // round the person must be better by more (the way there is flown at views in between), and a
  // forced switch (the current view occluded or in collision) takes the valid view of the lowest error
  // plus this price, a view aside rather than the mirror view.
  double switch_gain_per_radian = 0.02;
  void validate() const;
};

enum class ViewpointStatus { kValid, kInCollision, kOccluded, kUnreachable };
const char* toString(ViewpointStatus status);

struct ViewpointCandidate {
  int cell = -1;
  double error = 1.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  ViewpointStatus status = ViewpointStatus::kUnreachable;
};

struct ViewpointDecision {
  std::optional<ViewpointCandidate> chosen;       // empty: no valid viewpoint at all
  std::optional<ViewpointCandidate> second_best;  // the best valid alternative to the chosen one
  int rank = -1;       // position of the chosen cell in the field's ranking by error (0 = best)
  std::string reason;  // why this one, for rviz and logs
  std::vector<ViewpointCandidate> candidates;  // every cell, ranked by error
};

class ViewpointSelector {
 public:
  explicit ViewpointSelector(const ViewpointSelectorConfig& config = {});

  // subject_heading: the world yaw the subject faces; the current view is kept relative to it.
  ViewpointDecision select(const PerceptionField& field, const mapping::OccupancyGrid& grid, const mapping::EsdfMap& esdf,
                           double subject_heading = 0.0);
  // Forgets the current choice (a new subject, a reset).
  void reset() { current_.reset(); }

  ViewpointCandidate evaluate(const PerceptionField& field, int cell, const mapping::OccupancyGrid& grid,
                              const mapping::EsdfMap& esdf) const;
  // Whether a viewpoint is usable for watching a subject whose root is at `subject`.
  ViewpointStatus check(const Eigen::Vector3d& viewpoint, const Eigen::Vector3d& subject,
                        const mapping::OccupancyGrid& grid, const mapping::EsdfMap& esdf) const;
  const ViewpointSelectorConfig& config() const { return config_; }
  // The subject's root (on the ground) under a field centred look_at_height above it.
  Eigen::Vector3d subjectRoot(const PerceptionField& field) const {
    return field.centre() - Eigen::Vector3d(0.0, 0.0, config_.look_at_height);
  }

 private:
  bool lineOfSightClear(const Eigen::Vector3d& from, const Eigen::Vector3d& subject, const mapping::OccupancyGrid& grid) const;
  // The valid candidate other than `current` of the lowest error plus the price of the turn to it
  // from `current` round the field's centre; nullptr if there is none.
  const ViewpointCandidate* cheapestMoveFrom(const ViewpointCandidate& current, const Eigen::Vector3d& centre,
                                             const std::vector<ViewpointCandidate>& candidates, double* cost) const;

  // The current choice, kept relative to the subject's heading: fields arrive with different camera
  // bearings, and a subject who turns round turns the view with them, as the fixed views turn.
  struct Choice {
    double azimuth_from_heading;
    int elevation_row;
    bool fallback;  // chosen while a better-ranked view was in collision or occluded
  };

  ViewpointSelectorConfig config_;
  std::optional<Choice> current_;
};

}  // namespace active_hpe::planning
