#include "ros_params.h"

#include <cmath>
#include <stdexcept>

#include "active_hpe/ros/param_reader.h"

namespace active_hpe::planning {
namespace {

template <typename T>
void read(const ros::NodeHandle& nh, const std::string& key, T* value) {
  ParamReader(nh).read(key, *value);
}

void readDegrees(const ros::NodeHandle& nh, const std::string& key, double* radians) {
  double degrees = *radians * 180.0 / M_PI;
  read(nh, key, &degrees);
  *radians = degrees * M_PI / 180.0;
}

}  // namespace

void PlannerNodeConfig::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(!map_name.empty(), "map_name must not be empty");
  require(replan_rate > 0.0, "replan_rate must be > 0");
  require(safety_check_rate > 0.0, "safety_check_rate must be > 0");
  require(replan_latency >= 0.0, "replan_latency must be >= 0");
  require(max_tracking_error > 0.0, "max_tracking_error must be > 0");
  require(visualization_rate > 0.0, "visualization_rate must be > 0");
}

TrackingPlannerConfig trackingPlannerConfigFromRos(const ros::NodeHandle& nh) {
  TrackingPlannerConfig c;
  std::string mode = toString(c.mode);
  read(nh, "mode", &mode);
  const auto parsed = parseViewMode(mode);
  if (!parsed) throw std::invalid_argument("mode must be active, front, side or back, got '" + mode + "'");
  c.mode = *parsed;

  read(nh, "max_velocity", &c.trajectory.max_velocity);
  read(nh, "max_acceleration", &c.trajectory.max_acceleration);
  KinodynamicAstarConfig& a = c.trajectory.front_end;
  read(nh, "front_end/time_weight", &a.time_weight);
  read(nh, "front_end/horizon", &a.horizon);
  read(nh, "front_end/max_nodes", &a.max_nodes);
  read(nh, "front_end/sample_interval", &a.sample_interval);
  BsplineOptimizerConfig& o = c.trajectory.optimizer;
  read(nh, "optimizer/smoothness_weight", &o.smoothness_weight);
  read(nh, "optimizer/collision_weight", &o.collision_weight);
  read(nh, "optimizer/feasibility_weight", &o.feasibility_weight);
  read(nh, "optimizer/fitness_weight", &o.fitness_weight);
  read(nh, "optimizer/lambda_p", &o.field_weight);
  read(nh, "optimizer/safety_margin", &o.safety_margin);
  read(nh, "optimizer/min_clearance", &o.min_clearance);
  read(nh, "optimizer/max_iterations", &o.max_iterations);
  read(nh, "retiming/normal_acceleration_share", &c.trajectory.retiming.normal_acceleration_share);
  read(nh, "retiming/limit_margin", &c.trajectory.retiming.limit_margin);
  read(nh, "observed_space/enabled", &c.trajectory.observed_space.enabled);
  read(nh, "observed_space/body_radius", &c.trajectory.observed_space.body_radius);
  read(nh, "observed_space/stop_margin", &c.trajectory.observed_space.stop_margin);
  ViewpointSelectorConfig& v = c.viewpoints;
  read(nh, "viewpoints/look_at_height", &v.look_at_height);
  read(nh, "viewpoints/collision_margin", &v.collision_margin);
  read(nh, "viewpoints/min_height", &v.min_height);
  read(nh, "viewpoints/max_height", &v.max_height);
  read(nh, "viewpoints/switch_gain", &v.switch_gain);
  read(nh, "viewpoints/subject_clearance", &v.subject_clearance);
  read(nh, "field/min_distance", &c.field.min_distance);
  read(nh, "field/max_distance", &c.field.max_distance);
  read(nh, "field/band_weight", &c.field.band_weight);
  v.preferred_distance = 0.5 * (c.field.min_distance + c.field.max_distance);
  read(nh, "pesdf/lambda", &c.pesdf.lambda);
  read(nh, "pesdf/rho", &c.pesdf.rho);
  read(nh, "prediction_time", &c.prediction_time);
  read(nh, "field_hold_time", &c.field_hold_time);
  readDegrees(nh, "default_view_angle_deg", &c.default_view_angle);
  readDegrees(nh, "baseline_elevation_deg", &c.baseline_elevation);
  c.validate();
  return c;
}

PlannerStateMachineConfig plannerStateMachineConfigFromRos(const ros::NodeHandle& nh) {
  PlannerStateMachineConfig c;
  read(nh, "odometry_timeout", &c.odometry_timeout);
  read(nh, "subject_timeout", &c.subject_timeout);
  read(nh, "max_plan_failures", &c.max_plan_failures);
  c.validate();
  return c;
}

PlannerNodeConfig plannerNodeConfigFromRos(const ros::NodeHandle& nh) {
  PlannerNodeConfig c;
  read(nh, "map_name", &c.map_name);
  read(nh, "frame_id", &c.frame_id);
  read(nh, "replan_rate", &c.replan_rate);
  read(nh, "safety_check_rate", &c.safety_check_rate);
  read(nh, "replan_latency", &c.replan_latency);
  read(nh, "max_tracking_error", &c.max_tracking_error);
  read(nh, "visualization_rate", &c.visualization_rate);
  c.validate();
  return c;
}

}  // namespace active_hpe::planning
