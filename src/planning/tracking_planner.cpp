#include "active_hpe/planning/tracking_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "active_hpe/common/angles.h"
#include "active_hpe/common/thread_cpu_clock.h"
#include "active_hpe/planning/esdf_distance_field.h"
#include "active_hpe/planning/observed_space.h"

namespace active_hpe::planning {
namespace {

// The point nearest `to` on the segment from `from` to `to`, walking back towards `from` in steps of
// `spacing` (m), at which `usable` holds; none if it holds nowhere short of `from`.
template <typename Predicate>
std::optional<Eigen::Vector3d> lastPointWhere(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double spacing,
                                              Predicate usable) {
  const Eigen::Vector3d line = to - from;
  const double length = line.norm();
  if (length < 1e-9) return std::nullopt;
  for (double s = length; s > 0.0; s -= spacing) {
    const Eigen::Vector3d p = from + line * (s / length);
    if (usable(p)) return p;
  }
  return std::nullopt;
}

double elapsedMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// The view angle of a fixed-view mode, from the subject's heading.
double modeViewAngle(ViewMode mode) {
  switch (mode) {
    case ViewMode::kSide: return 0.5 * M_PI;
    case ViewMode::kBack: return M_PI;
    default: return 0.0;
  }
}

// A 1-D spline through samples at a uniform interval, with end slopes from the samples.
UniformBspline fitScalar(const Eigen::RowVectorXd& samples, double interval) {
  const int n = static_cast<int>(samples.size());
  Eigen::VectorXd start_rate(1), end_rate(1), zero = Eigen::VectorXd::Zero(1);
  start_rate[0] = (samples[1] - samples[0]) / interval;
  end_rate[0] = (samples[n - 1] - samples[n - 2]) / interval;
  return UniformBspline::fit(samples, interval, start_rate, zero, end_rate, zero);
}

}  // namespace

const char* toString(ViewMode mode) {
  switch (mode) {
    case ViewMode::kActive: return "active";
    case ViewMode::kFront: return "front";
    case ViewMode::kSide: return "side";
    case ViewMode::kBack: return "back";
  }
  return "?";
}

std::optional<ViewMode> parseViewMode(const std::string& name) {
  for (ViewMode mode : {ViewMode::kActive, ViewMode::kFront, ViewMode::kSide, ViewMode::kBack})
    if (name == toString(mode)) return mode;
  return std::nullopt;
}

void TrackingPlannerConfig::validate() const {
  trajectory.validate();
  viewpoints.validate();
  field.validate();
  pesdf.validate();
  visibility.validate();
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("TrackingPlannerConfig." + what);
  };
  require(prediction_time >= 0.0, "prediction_time must be >= 0");
  require(field_hold_time > 0.0, "field_hold_time must be > 0");
  require(std::abs(baseline_elevation) < 0.5 * M_PI, "baseline_elevation must be within (-pi/2, pi/2)");
  require(goal_search_step > 0.0, "goal_search_step must be > 0");
  require(goal_search_steps >= 0, "goal_search_steps must be >= 0");
  require(max_orbit_step > 0.0 && max_orbit_step <= M_PI, "max_orbit_step must be in (0, pi]");
  require(heading_speed > 0.0, "heading_speed must be > 0");
  require(subject_keep_out >= 0.0 && subject_keep_out < field.min_distance,
          "subject_keep_out must be in [0, field.min_distance)");
  require(viewpoints.preferred_distance >= field.min_distance && viewpoints.preferred_distance <= field.max_distance,
          "viewpoints.preferred_distance must lie in [field.min_distance, field.max_distance]");
}

TrackingPlanner::TrackingPlanner(const TrackingPlannerConfig& config)
    : config_(config), trajectory_planner_(config_.trajectory), selector_(config_.viewpoints),
      pesdf_(config_.pesdf) {
  config_.validate();
}

void TrackingPlanner::rebuildPlanners() {
  config_.validate();
  trajectory_planner_ = TrajectoryPlanner(config_.trajectory);
  selector_ = ViewpointSelector(config_.viewpoints);
  pesdf_ = PEsdf(config_.pesdf);
}

void TrackingPlanner::setMode(ViewMode mode) {
  config_.mode = mode;
  selector_.reset();
}

void TrackingPlanner::setWeights(double lambda, double lambda_p, double min_distance, double max_distance) {
  TrackingPlannerConfig updated = config_;
  updated.pesdf.lambda = lambda;
  updated.trajectory.optimizer.field_weight = lambda_p;
  updated.field.min_distance = min_distance;
  updated.field.max_distance = max_distance;
  updated.viewpoints.preferred_distance = 0.5 * (min_distance + max_distance);
  updated.validate();  // throws before anything changes
  config_ = updated;
  rebuildPlanners();
}

std::optional<Eigen::Vector3d> TrackingPlanner::fixedViewGoal(double view_angle, const Eigen::Vector3d& subject,
                                                              double heading, const mapping::MapSnapshot& map,
                                                              std::string* reason) const {
  const double distance = config_.viewpoints.preferred_distance;
  const double elevation = config_.baseline_elevation;
  const Eigen::Vector3d centre = subject + Eigen::Vector3d(0.0, 0.0, config_.viewpoints.look_at_height);
  // The view angle itself, then alternately a step more to each side.
  for (int k = 0; k <= 2 * config_.goal_search_steps; ++k) {
    const int side = (k % 2 == 1) ? 1 : -1;
    const double offset = side * ((k + 1) / 2) * config_.goal_search_step;
    const double yaw = heading + view_angle + offset;
    const Eigen::Vector3d goal =
        centre + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(yaw), std::cos(elevation) * std::sin(yaw),
                                            std::sin(elevation));
    if (!map.grid.inWindow(goal)) {
      *reason = "the view is beyond the local map: approaching it";
      return goal;  // plan() heads for it through the window's edge
    }
    const ViewpointStatus status = selector_.check(goal, subject, map.grid, map.esdf);
    if (status == ViewpointStatus::kValid) {
      *reason = k == 0 ? "the fixed view" : "the fixed view is blocked: " + std::to_string(offset * 180.0 / M_PI) + " deg beside it";
      return goal;
    }
  }
  *reason = "no usable viewpoint near the fixed view";
  return std::nullopt;
}

TrackingPlan TrackingPlanner::plan(double time, const VehicleState& vehicle, const SubjectState& subject,
                                   const FieldObservation* field, const mapping::MapSnapshot& map) {
  const auto start = std::chrono::steady_clock::now();
  const double start_cpu_ms = active_hpe::threadCpuMs();
  TrackingPlan plan;
  const auto finish = [&]() {
    plan.total_ms = elapsedMs(start);
    plan.total_cpu_ms = active_hpe::threadCpuMs() - start_cpu_ms;
    return plan;
  };
  const Eigen::Vector3d predicted = subject.predict(time + config_.prediction_time);
  const FieldCost* pose_cost = nullptr;
  std::optional<PoseCost> active_cost;

  const bool field_fresh = field && time - field->stamp <= config_.field_hold_time;
  if (config_.mode == ViewMode::kActive && field_fresh) {
    last_field_.emplace(field->num_azimuth, field->elevations, field->errors,
                        predicted + Eigen::Vector3d(0.0, 0.0, config_.viewpoints.look_at_height), field->camera_bearing,
                        config_.field);
    plan.decision = selector_.select(*last_field_, map.grid, map.esdf, subject.heading);
    if (plan.decision->chosen) {
      plan.goal = plan.decision->chosen->position;
      plan.goal_reason = plan.decision->reason;
      pesdf_.rebuild(map.esdf, *last_field_);  // lazy: costs only the cells this plan reads
      active_cost.emplace(pesdf_);
      pose_cost = &*active_cost;
    } else {
      plan.goal = fixedViewGoal(config_.default_view_angle, predicted, subject.heading, map, &plan.goal_reason);
      plan.goal_reason = plan.decision->reason + "; default view: " + plan.goal_reason;
    }
  } else {
    const double angle = config_.mode == ViewMode::kActive ? config_.default_view_angle : modeViewAngle(config_.mode);
    plan.goal = fixedViewGoal(angle, predicted, subject.heading, map, &plan.goal_reason);
    if (config_.mode == ViewMode::kActive)
      plan.goal_reason = std::string(field ? "the field is too old" : "no field yet") + "; default view: " + plan.goal_reason;
  }
  plan.goal_ms = elapsedMs(start);
  if (!plan.goal) return finish();

  PlanningProblem problem;
  problem.start_position = vehicle.position;
  problem.start_velocity = vehicle.velocity;
  problem.goal_position = *plan.goal;
  problem.goal_velocity = Eigen::Vector3d(subject.velocity.x(), subject.velocity.y(), 0.0);
  if (!map.grid.inWindow(*plan.goal)) {
    // The straight line from a drone behind the subject to a view in front of them crosses the
    // subject's keep-out: round a subject in the map, go round them.
    const Eigen::Vector3d centre = predicted + Eigen::Vector3d(0.0, 0.0, config_.viewpoints.look_at_height);
    std::optional<Eigen::Vector3d> waypoint;
    if (map.grid.inWindow(centre)) waypoint = orbitWaypoint(vehicle.position, *plan.goal, centre, map);
    if (!waypoint) waypoint = waypointTowards(vehicle.position, *plan.goal, map);
    if (!waypoint) {
      plan.goal_reason += "; no free waypoint towards it";
      return finish();
    }
    problem.goal_position = *waypoint;
  }
  if (config_.trajectory.observed_space.enabled)
    problem.goal_position = observedApproach(vehicle.position, problem.goal_position, map.grid);
  std::optional<SubjectKeepOut> keep_out;
  if (config_.subject_keep_out > 0.0) keep_out.emplace(subject.predict(time), predicted, config_.subject_keep_out);
  problem.subject = keep_out ? &*keep_out : nullptr;
  const EsdfDistanceField distance(map.esdf);
  const auto front_end_start = std::chrono::steady_clock::now();
  const AstarResult front_end = trajectory_planner_.searchFrontEnd(map.grid, problem);
  plan.front_end_ms = elapsedMs(front_end_start);
  const auto optimization_start = std::chrono::steady_clock::now();
  std::optional<SubjectVisibility> visibility;
  if (config_.trajectory.optimizer.visibility_weight > 0.0)
    visibility.emplace(distance, subject.predict(time) + Eigen::Vector3d(0.0, 0.0, config_.viewpoints.look_at_height),
                       Eigen::Vector3d(subject.velocity.x(), subject.velocity.y(), 0.0), config_.prediction_time,
                       config_.visibility);
  CostTerms terms;
  terms.field = pose_cost;
  terms.subject = problem.subject;
  terms.visibility = visibility ? &*visibility : nullptr;
  plan.path = trajectory_planner_.optimizeFrontEndPath(map.grid, distance, front_end, terms);
  // The line of sight is a preference: where keeping it would not leave a clear, feasible curve
  // (a shadow crossed close by its trunk), the way is planned without it.
  if (!plan.path.ok() && terms.visibility != nullptr && front_end.ok()) {
    terms.visibility = nullptr;
    plan.path = trajectory_planner_.optimizeFrontEndPath(map.grid, distance, front_end, terms);
  }
  plan.optimization_ms = elapsedMs(optimization_start);
  if (plan.path.ok()) {
    plan.trajectory = Trajectory{0, time, *plan.path.trajectory, std::nullopt, std::nullopt};
    addYawAndPitch(time, vehicle, subject, &*plan.trajectory);
  }
  return finish();
}

std::optional<Eigen::Vector3d> TrackingPlanner::orbitWaypoint(const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                                              const Eigen::Vector3d& centre,
                                                              const mapping::MapSnapshot& map) const {
  const Eigen::Vector2d to_goal = (goal - centre).head<2>(), to_vehicle = (from - centre).head<2>();
  if (to_vehicle.norm() < 1e-6) return std::nullopt;
  const double vehicle_bearing = std::atan2(to_vehicle.y(), to_vehicle.x());
  const double turn = active_hpe::wrapToPi(std::atan2(to_goal.y(), to_goal.x()) - vehicle_bearing);
  const double bearing = vehicle_bearing + std::clamp(turn, -config_.max_orbit_step, config_.max_orbit_step);
  const Eigen::Vector3d p(centre.x() + to_goal.norm() * std::cos(bearing), centre.y() + to_goal.norm() * std::sin(bearing),
                          goal.z());
  if (!map.grid.inWindow(p) || map.grid.isInflatedOccupied(p) || map.esdf.distance(p) < config_.viewpoints.collision_margin)
    return std::nullopt;
  return p;
}

std::optional<Eigen::Vector3d> TrackingPlanner::waypointTowards(const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                                                const mapping::MapSnapshot& map) const {
  // The last point of the straight line to the goal that is inside the window with a margin of a
  // metre; back along the line from there until a cell is free of the inflated map.
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1.0);
  const Eigen::Vector3d low = map.grid.windowMinCorner() + margin, high = map.grid.windowMaxCorner() - margin;
  const Eigen::Vector3d direction = goal - from;
  double reach = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (direction[a] > 1e-9) reach = std::min(reach, (high[a] - from[a]) / direction[a]);
    if (direction[a] < -1e-9) reach = std::min(reach, (low[a] - from[a]) / direction[a]);
  }
  return lastPointWhere(from, from + reach * direction, map.grid.resolution(), [&](const Eigen::Vector3d& p) {
    return map.grid.inWindow(p) && !map.grid.isInflatedOccupied(p) &&
           map.esdf.distance(p) >= config_.viewpoints.collision_margin;
  });
}

Eigen::Vector3d TrackingPlanner::observedApproach(const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                                  const mapping::OccupancyGrid& grid) const {
  // Near the start the front end keeps to observed space, and a goal there that the camera has not
  // seen (a view above the drone, which a level depth camera never sees) is refused outright: the
  // last observed point of the straight line towards it is as close as the drone can commit to.
  const Eigen::Vector3d line = goal - from;
  if (line.norm() > config_.trajectory.front_end.observed_radius || line.norm() < 1e-9) return goal;
  const Eigen::Vector3d direction = line.normalized();
  return lastPointWhere(from, goal, 0.5 * grid.resolution(), [&](const Eigen::Vector3d& p) {
           return !grid.isInflatedOccupied(p) && isObserved(grid, p, direction, from, config_.trajectory.observed_space);
         }).value_or(from);
}

void TrackingPlanner::addYawAndPitch(double time, const VehicleState& vehicle, const SubjectState& subject,
                                     Trajectory* trajectory) const {
  const UniformBspline& position = trajectory->position;
  const double interval = position.knotSpan();
  const int samples = static_cast<int>(std::lround(position.duration() / interval)) + 1;  // one per knot
  Eigen::RowVectorXd yaw(samples), pitch(samples);
  double previous_yaw = vehicle.yaw;
  for (int k = 0; k < samples; ++k) {
    const double t = std::min(k * interval, position.duration());
    const Eigen::Vector3d p = position.evaluate(t);
    const Eigen::Vector3d look_at =
        subject.predict(time + t) + Eigen::Vector3d(0.0, 0.0, config_.viewpoints.look_at_height);
    const Eigen::Vector3d to_subject = look_at - p;
    const Eigen::Vector2d towards_subject = to_subject.head<2>().normalized();
    const Eigen::Vector2d heading = position.evaluateDerivative(t, 1).head<2>() + config_.heading_speed * towards_subject;
    // Unwrapped: each sample continues from the previous one, the first from the vehicle's yaw.
    previous_yaw += active_hpe::wrapToPi(std::atan2(heading.y(), heading.x()) - previous_yaw);
    yaw[k] = previous_yaw;
    pitch[k] = std::atan2(-to_subject.z(), to_subject.head<2>().norm());  // positive down
  }
  trajectory->yaw = fitScalar(yaw, interval);
  trajectory->pitch = fitScalar(pitch, interval);
}

}  // namespace active_hpe::planning
