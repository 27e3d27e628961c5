#pragma once
// One replanning cycle of the subject-tracking planner (the PlannerNodelet's brain, without ROS):
//  1. predict the subject a short time ahead (constant velocity);
//  2. choose the goal viewpoint: in `active` mode from PoseErrNet's perception field through the
//     ViewpointSelector, with J_pose over the P-ESDF in the optimizer; in the Auto-Filmer-style
//     baselines `front`, `side`, `back` at a fixed view angle (0, 90, 180 deg) from the subject's
//     heading, without J_pose; a field too old falls back to the default view;
//  3. plan to it (kinodynamic A* + B-spline optimisation, TrajectoryPlanner);
//  4. add a yaw spline that turns the body (and its depth camera) towards where it flies, and a gimbal
//     pitch spline that keeps the subject centred (the gimbal pans to the subject itself).

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "active_hpe/mapping/map_snapshot.h"
#include "active_hpe/planning/pesdf.h"
#include "active_hpe/planning/trajectory.h"
#include "active_hpe/planning/trajectory_planner.h"
#include "active_hpe/planning/subject_keep_out.h"
#include "active_hpe/planning/subject_visibility.h"
#include "active_hpe/planning/viewpoint_selector.h"

namespace active_hpe::planning {

enum class ViewMode { kActive, kFront, kSide, kBack };
const char* toString(ViewMode mode);
std::optional<ViewMode> parseViewMode(const std::string& name);

struct SubjectState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // root: on the ground under the pelvis
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double heading = 0.0;  // rad, world yaw of the facing direction
  double stamp = 0.0;    // s
  Eigen::Vector3d predict(double time) const { return position + (time - stamp) * velocity; }
};

// A PerceptionField message's content.
struct FieldObservation {
  int num_azimuth = 0;
  std::vector<double> elevations;  // rad
  std::vector<float> errors;       // e * num_azimuth + a
  double camera_bearing = 0.0;     // rad: world yaw from the subject to the camera that took the image
  double stamp = 0.0;              // s
};

struct VehicleState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

struct TrackingPlannerConfig {
  TrajectoryPlannerConfig trajectory;
  ViewpointSelectorConfig viewpoints;
  PerceptionFieldConfig field;
  PEsdfConfig pesdf;
  // The subject's line of sight along the trajectory, in every mode (its weight is the optimizer's
  // visibility_weight; 0: off); the subject is predicted up to prediction_time ahead.
  SubjectVisibilityConfig visibility;
  ViewMode mode = ViewMode::kActive;
  double prediction_time = 1.0;        // s: the goal is placed where the subject will be then
  double field_hold_time = 1.5;        // s: an older field no longer guides
  double default_view_angle = 0.0;     // rad from the heading, without a field (front)
  double baseline_elevation = 0.35;    // rad above the horizontal, fixed-view modes and the default view
  double goal_search_step = 0.2618;    // rad (15 deg): a fixed view in collision looks this far to each side
  int goal_search_steps = 6;
  // rad: a view beyond the local map, round a subject inside it, is approached along the circle round
  // the subject, at most this far round per plan, not along the straight line through them.
  double max_orbit_step = 1.0472;
  // m: the optimizer keeps the vehicle this far (horizontally) from the subject's path from now to
  // prediction_time ahead (subject_keep_out.h), in every mode; 0: no keep-out. Below field.min_distance.
  double subject_keep_out = 2.0;
  // m/s: the body faces the sum of its horizontal velocity and this speed towards the subject: the
  // subject when hovering, the way ahead when flying faster, so the depth camera sees where it goes.
  double heading_speed = 0.5;
  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct TrackingPlan {
  PlanResult path;                        // status and the position spline
  std::optional<Trajectory> trajectory;   // position + yaw + pitch, start_time = the request's time (id 0)
  std::optional<Eigen::Vector3d> goal;    // empty: no usable viewpoint
  std::string goal_reason;
  std::optional<ViewpointDecision> decision;  // active mode with a field
  // For diagnostics only: wall time of the stages (the goal: viewpoint selection and the P-ESDF), and
  // the CPU time this thread spent on the whole plan (unaffected by other processes on a shared machine).
  double goal_ms = 0.0, front_end_ms = 0.0, optimization_ms = 0.0, total_ms = 0.0, total_cpu_ms = 0.0;
  bool ok() const { return trajectory.has_value(); }
};

class TrackingPlanner {
 public:
  explicit TrackingPlanner(const TrackingPlannerConfig& config = {});

  const TrackingPlannerConfig& config() const { return config_; }
  void setMode(ViewMode mode);
  // The run-time weights: lambda of the P-ESDF merge, lambda_p of J_pose, the viewing distance band.
  void setWeights(double lambda, double lambda_p, double min_distance, double max_distance);

  TrackingPlan plan(double time, const VehicleState& vehicle, const SubjectState& subject,
                    const FieldObservation* field, const mapping::MapSnapshot& map);

  // The P-ESDF of the last active plan (for rviz), over the map that plan was given: valid while that
  // map snapshot lives.
  const PEsdf& pesdf() const { return pesdf_; }
  // The field of the last active plan, placed at the predicted subject.
  const std::optional<PerceptionField>& lastField() const { return last_field_; }

 private:
  std::optional<Eigen::Vector3d> fixedViewGoal(double view_angle, const Eigen::Vector3d& subject, double heading,
                                               const mapping::MapSnapshot& map, std::string* reason) const;
  // A goal beyond the local map is approached through a free point near the window's edge.
  std::optional<Eigen::Vector3d> waypointTowards(const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                                 const mapping::MapSnapshot& map) const;
  // A view beyond the local map round a subject (centre) inside it: the point of the same distance
  // and height at most max_orbit_step round from the vehicle's bearing towards the view's, if free.
  std::optional<Eigen::Vector3d> orbitWaypoint(const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                               const Eigen::Vector3d& centre, const mapping::MapSnapshot& map) const;
  // The goal, or with observed space the nearest point towards it that the front end may end at.
  Eigen::Vector3d observedApproach(const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                   const mapping::OccupancyGrid& grid) const;
  void addYawAndPitch(double time, const VehicleState& vehicle, const SubjectState& subject, Trajectory* trajectory) const;
  void rebuildPlanners();

  TrackingPlannerConfig config_;
  TrajectoryPlanner trajectory_planner_;
  ViewpointSelector selector_;
  PEsdf pesdf_;
  std::optional<PerceptionField> last_field_;
};

}  // namespace active_hpe::planning
