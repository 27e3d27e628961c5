#include "ros_params.h"

#include <cmath>
#include <stdexcept>

#include "active_hpe/ros/param_reader.h"

namespace active_hpe::planning {
namespace {

template <typename T>
void read(ParamReader& p, const std::string& key, T* value) {
  p.read(key, *value);
}

void readDegrees(ParamReader& p, const std::string& key, double* radians) {
  double degrees = *radians * 180.0 / M_PI;
  read(p, key, &degrees);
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
  require(!frame_ack || !map_node.empty(), "map_node must name the mapping nodelet with frame_ack");
}

TrackingPlannerConfig trackingPlannerConfigFromRos(ParamReader& p) {
  TrackingPlannerConfig c;
  std::string mode = toString(c.mode);
  read(p, "mode", &mode);
  const auto parsed = parseViewMode(mode);
  if (!parsed) throw std::invalid_argument("mode must be active, front, side or back, got '" + mode + "'");
  c.mode = *parsed;

  read(p, "max_velocity", &c.trajectory.max_velocity);
  read(p, "max_acceleration", &c.trajectory.max_acceleration);
  KinodynamicAstarConfig& a = c.trajectory.front_end;
  read(p, "front_end/time_weight", &a.time_weight);
  read(p, "front_end/horizon", &a.horizon);
  read(p, "front_end/max_nodes", &a.max_nodes);
  read(p, "front_end/sample_interval", &a.sample_interval);
  BsplineOptimizerConfig& o = c.trajectory.optimizer;
  read(p, "optimizer/smoothness_weight", &o.smoothness_weight);
  read(p, "optimizer/collision_weight", &o.collision_weight);
  read(p, "optimizer/feasibility_weight", &o.feasibility_weight);
  read(p, "optimizer/fitness_weight", &o.fitness_weight);
  read(p, "optimizer/lambda_p", &o.field_weight);
  read(p, "optimizer/subject_weight", &o.subject_weight);
  read(p, "optimizer/visibility_weight", &o.visibility_weight);
  read(p, "optimizer/safety_margin", &o.safety_margin);
  read(p, "optimizer/min_clearance", &o.min_clearance);
  read(p, "optimizer/max_iterations", &o.max_iterations);
  read(p, "retiming/normal_acceleration_share", &c.trajectory.retiming.normal_acceleration_share);
  read(p, "retiming/limit_margin", &c.trajectory.retiming.limit_margin);
  read(p, "observed_space/enabled", &c.trajectory.observed_space.enabled);
  read(p, "observed_space/body_radius", &c.trajectory.observed_space.body_radius);
  read(p, "observed_space/stop_margin", &c.trajectory.observed_space.stop_margin);
  ViewpointSelectorConfig& v = c.viewpoints;
  read(p, "viewpoints/look_at_height", &v.look_at_height);
  read(p, "viewpoints/collision_margin", &v.collision_margin);
  read(p, "viewpoints/min_height", &v.min_height);
  read(p, "viewpoints/max_height", &v.max_height);
  read(p, "viewpoints/switch_gain", &v.switch_gain);
  read(p, "viewpoints/switch_gain_per_radian", &v.switch_gain_per_radian);
  read(p, "viewpoints/subject_clearance", &v.subject_clearance);
  read(p, "field/min_distance", &c.field.min_distance);
  read(p, "field/max_distance", &c.field.max_distance);
  read(p, "field/band_weight", &c.field.band_weight);
  v.preferred_distance = 0.5 * (c.field.min_distance + c.field.max_distance);
  read(p, "pesdf/lambda", &c.pesdf.lambda);
  read(p, "pesdf/rho", &c.pesdf.rho);
  read(p, "visibility/margin", &c.visibility.margin);
  read(p, "visibility/spacing", &c.visibility.spacing);
  read(p, "visibility/subject_clearance", &c.visibility.subject_clearance);
  read(p, "prediction_time", &c.prediction_time);
  read(p, "subject_keep_out", &c.subject_keep_out);
  read(p, "heading_speed", &c.heading_speed);
  read(p, "field_hold_time", &c.field_hold_time);
  readDegrees(p, "default_view_angle_deg", &c.default_view_angle);
  readDegrees(p, "baseline_elevation_deg", &c.baseline_elevation);
  c.validate();
  return c;
}

PlannerStateMachineConfig plannerStateMachineConfigFromRos(ParamReader& p) {
  PlannerStateMachineConfig c;
  read(p, "odometry_timeout", &c.odometry_timeout);
  read(p, "subject_timeout", &c.subject_timeout);
  read(p, "max_plan_failures", &c.max_plan_failures);
  c.validate();
  return c;
}

PlannerNodeConfig plannerNodeConfigFromRos(ParamReader& p) {
  PlannerNodeConfig c;
  read(p, "map_name", &c.map_name);
  read(p, "frame_id", &c.frame_id);
  read(p, "replan_rate", &c.replan_rate);
  read(p, "safety_check_rate", &c.safety_check_rate);
  read(p, "replan_latency", &c.replan_latency);
  read(p, "max_tracking_error", &c.max_tracking_error);
  read(p, "visualization_rate", &c.visualization_rate);
  read(p, "frame_ack", &c.frame_ack);
  read(p, "map_node", &c.map_node);
  c.validate();
  return c;
}

}  // namespace active_hpe::planning
