// PlannerNodelet: the perception-aware tracking planner (Auto-Filmer's planning FSM), in the same
// manager as MappingNodelet, whose map it reads by pointer (MapRegistry).
//   in:  ~odom (nav_msgs/Odometry), ~subject (active_hpe/HumanState),
//        ~perception_field (active_hpe/PerceptionField)
//   out: ~bspline (active_hpe/Bspline), ~heartbeat (std_msgs/Empty),
//        ~diagnostics (diagnostic_msgs/DiagnosticArray), ~field_markers (MarkerArray),
//        ~pesdf_slice (PointCloud2), ~trajectory_path (nav_msgs/Path)
//   services: ~set_mode (active_hpe/SetMode), ~set_weights (active_hpe/SetWeights)
// With ~frame_ack (the simulator's lockstep) it plans once per camera frame instead of on a timer:
//   in:  /sim/frame_ack (std_msgs/Header: map_node's says the map has the frame)
//   out: /sim/frame_ack, once the frame is planned
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Header.h>
#include <tf2/utils.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "active_hpe/HumanState.h"
#include "active_hpe/PerceptionField.h"
#include "active_hpe/SetMode.h"
#include "active_hpe/SetWeights.h"
#include "active_hpe/mapping/map_snapshot.h"
#include "active_hpe/planning/bspline_msg.h"
#include "active_hpe/planning/planner_state_machine.h"
#include "active_hpe/planning/tracking_planner.h"
#include "active_hpe/planning/trajectory_execution.h"
#include "active_hpe/ros/frame_acknowledger.h"
#include "perception_markers.h"
#include "ros_params.h"

namespace active_hpe::planning {

class PlannerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getPrivateNodeHandle();  // single-threaded: callbacks never overlap
    try {
      ParamReader params(nh);
      node_config_ = plannerNodeConfigFromRos(params);
      planner_ = std::make_unique<TrackingPlanner>(trackingPlannerConfigFromRos(params));
      fsm_config_ = plannerStateMachineConfigFromRos(params);
      params.refuseUnknown();
      fsm_ = std::make_unique<PlannerStateMachine>(fsm_config_);
    } catch (const std::exception& error) {
      NODELET_FATAL("PlannerNodelet: invalid parameter: %s", error.what());
      throw;
    }
    bspline_pub_ = nh.advertise<active_hpe::Bspline>("bspline", 10);
    heartbeat_pub_ = nh.advertise<std_msgs::Empty>("heartbeat", 10);
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 10);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("field_markers", 2);
    pesdf_pub_ = nh.advertise<sensor_msgs::PointCloud2>("pesdf_slice", 2);
    path_pub_ = nh.advertise<nav_msgs::Path>("trajectory_path", 2);
    odom_sub_ = nh.subscribe("odom", 20, &PlannerNodelet::onOdometry, this);
    subject_sub_ = nh.subscribe("subject", 10, &PlannerNodelet::onSubject, this);
    field_sub_ = nh.subscribe("perception_field", 5, &PlannerNodelet::onField, this);
    mode_srv_ = nh.advertiseService("set_mode", &PlannerNodelet::onSetMode, this);
    weights_srv_ = nh.advertiseService("set_weights", &PlannerNodelet::onSetWeights, this);
    if (node_config_.frame_ack) {
      frame_ack_sub_ = nh.subscribe("/sim/frame_ack", 20, &PlannerNodelet::onFrameAck, this);
      acknowledger_.emplace(nh, getName(), [this] {
        return odom_sub_.getNumPublishers() > 0 && subject_sub_.getNumPublishers() > 0 &&
               field_sub_.getNumPublishers() > 0;
      });
      NODELET_INFO("PlannerNodelet: mode %s, map '%s', planning every camera frame (lockstep)",
                   toString(planner_->config().mode), node_config_.map_name.c_str());
      return;
    }
    replan_timer_ = nh.createTimer(ros::Duration(1.0 / node_config_.replan_rate), &PlannerNodelet::onReplanTimer, this);
    safety_timer_ = nh.createTimer(ros::Duration(1.0 / node_config_.safety_check_rate), &PlannerNodelet::onSafetyTimer, this);
    NODELET_INFO("PlannerNodelet: mode %s, map '%s', replanning at %.1f Hz", toString(planner_->config().mode),
                 node_config_.map_name.c_str(), node_config_.replan_rate);
  }

  // ---- inputs ----
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& p = msg->pose.pose.position;
    const auto& v = msg->twist.twist.linear;  // world axes (the simulator's convention)
    VehicleState state;
    state.position = Eigen::Vector3d(p.x, p.y, p.z);
    state.velocity = Eigen::Vector3d(v.x, v.y, v.z);
    state.yaw = tf2::getYaw(msg->pose.pose.orientation);
    if (!state.position.allFinite() || !state.velocity.allFinite() || !std::isfinite(state.yaw)) {
      NODELET_WARN_THROTTLE(2.0, "PlannerNodelet: dropping odometry with non-finite values");
      return;
    }
    vehicle_ = state;
    odometry_stamp_ = msg->header.stamp.toSec();
    planFrameWhenReady();
  }

  void onSubject(const active_hpe::HumanState::ConstPtr& msg) {
    SubjectState subject;
    subject.position = Eigen::Vector3d(msg->root.position.x, msg->root.position.y, msg->root.position.z);
    subject.velocity = Eigen::Vector3d(msg->velocity.x, msg->velocity.y, msg->velocity.z);
    subject.heading = msg->heading;
    subject.stamp = msg->header.stamp.toSec();
    if (!subject.position.allFinite() || !subject.velocity.allFinite() || !std::isfinite(subject.heading)) {
      NODELET_WARN_THROTTLE(2.0, "PlannerNodelet: dropping a HumanState with non-finite values");
      return;
    }
    subject_ = subject;
    planFrameWhenReady();
  }

  void onField(const active_hpe::PerceptionField::ConstPtr& msg) {
    takeField(msg);
    noteFrame(&field_frame_, msg->header.stamp.toSec());
    planFrameWhenReady();
  }

  void takeField(const active_hpe::PerceptionField::ConstPtr& msg) {
    if (!msg->valid) return;  // nothing seen: the last valid field keeps guiding until it is too old
    FieldObservation field;
    field.num_azimuth = static_cast<int>(msg->num_azimuth);
    field.elevations.assign(msg->elevations.begin(), msg->elevations.end());
    field.errors.assign(msg->errors.begin(), msg->errors.end());
    field.stamp = msg->header.stamp.toSec();
    const auto& c = msg->camera_pose.position;
    const auto& s = msg->subject_position;
    field.camera_bearing = std::atan2(c.y - s.y, c.x - s.x);
    try {
      PerceptionField(field.num_azimuth, field.elevations, field.errors, Eigen::Vector3d(s.x, s.y, s.z),
                      field.camera_bearing);  // validates sizes and values
    } catch (const std::invalid_argument& error) {
      NODELET_WARN_THROTTLE(2.0, "PlannerNodelet: dropping a malformed PerceptionField: %s", error.what());
      return;
    }
    field_ = std::move(field);
  }

  // ---- services ----
  bool onSetMode(active_hpe::SetMode::Request& request, active_hpe::SetMode::Response& response) {
    const auto mode = parseViewMode(request.mode);
    response.success = mode.has_value();
    if (!mode) {
      response.message = "unknown mode '" + request.mode + "': use active, front, side or back";
      return true;
    }
    planner_->setMode(*mode);
    response.message = std::string("mode ") + toString(*mode);
    NODELET_INFO("PlannerNodelet: %s", response.message.c_str());
    return true;
  }

  bool onSetWeights(active_hpe::SetWeights::Request& request, active_hpe::SetWeights::Response& response) {
    try {
      planner_->setWeights(request.lambda, request.lambda_p, request.min_distance, request.max_distance);
      response.success = true;
      response.message = "weights set";
    } catch (const std::invalid_argument& error) {
      response.success = false;
      response.message = error.what();
    }
    return true;
  }

  // ---- lockstep ----
  void onFrameAck(const std_msgs::Header::ConstPtr& msg) {
    if (msg->frame_id != node_config_.map_node) return;
    noteFrame(&map_frame_, msg->stamp.toSec());
    planFrameWhenReady();
  }

  // An input's newest frame time; one that goes back is a restarted simulator: the frames start again.
  void noteFrame(double* latest, double stamp) {
    if (stamp < *latest - kFrameTolerance) field_frame_ = map_frame_ = planned_frame_ = -1.0;
    *latest = std::max(*latest, stamp);
  }

  // The newest frame whose field and map are in, once the odometry and the subject of its time are
  // too: planned with exactly these inputs however the messages were ordered, so a run repeats.
  void planFrameWhenReady() {
    if (!acknowledger_) return;
    const double frame = std::min(field_frame_, map_frame_);
    if (frame <= planned_frame_ + kFrameTolerance) return;
    if (!odometry_stamp_ || *odometry_stamp_ < frame - kFrameTolerance) return;
    if (!subject_ || subject_->stamp < frame - kFrameTolerance) return;
    planned_frame_ = frame;
    const ros::Time now(frame);
    // A new trajectory has passed the planner's own checks on this frame's map; without one, the
    // executing trajectory must still be safe on it, or the vehicle holds.
    if (!plan(now) && executing_ && fsm_->shouldPlan()) {
      const auto map = mapping::MapRegistry::latest(node_config_.map_name);
      if (map) holdUnlessSafe(*map, now);
    }
    acknowledger_->acknowledge(now);
  }

  // ---- planning ----
  void onReplanTimer(const ros::TimerEvent&) { plan(ros::Time::now()); }

  // True when it published a new trajectory.
  bool plan(const ros::Time& now) {
    if (now < last_replan_tick_) forgetTheOldClock(now);
    last_replan_tick_ = now;
    publishHeartbeat();
    const auto map = mapping::MapRegistry::latest(node_config_.map_name);
    PlannerInputs inputs;
    if (odometry_stamp_) inputs.odometry_age = now.toSec() - *odometry_stamp_;
    if (subject_) inputs.subject_age = now.toSec() - subject_->stamp;
    inputs.have_map = map != nullptr;
    if (fsm_->update(inputs)) onStateChange(now);
    // Hovering because the subject was lost: hold (published on entry) until it is back.
    const bool subject_fresh = inputs.subject_age && *inputs.subject_age <= fsm_config_.subject_timeout;
    return fsm_->shouldPlan() && map && subject_fresh && replan(now, *map, acknowledger_ ? "frame" : "timer");
  }

  // Sim time jumped back (a restarted simulator): the inputs' stamps and the executing trajectory belong
  // to the old clock, and ages against the new one would make stale inputs look fresh.
  void forgetTheOldClock(const ros::Time& now) {
    NODELET_WARN("PlannerNodelet: sim time jumped back to %.2f s: dropping the inputs and the trajectory of the old clock",
                 now.toSec());
    vehicle_.reset();
    odometry_stamp_.reset();
    subject_.reset();
    field_.reset();
    executing_.reset();
  }

  // trigger: which check asked for it (diagnostics).
  // True when it published a new trajectory.
  bool replan(const ros::Time& now, const mapping::MapSnapshot& map, const char* trigger) {
    const double start_time = now.toSec() + node_config_.replan_latency;
    const VehicleState start = startState(start_time);
    const TrackingPlan plan = planner_->plan(start_time, start, *subject_, field_ ? &*field_ : nullptr, map);
    fsm_->onPlanResult(plan.ok());
    if (plan.ok()) {
      Trajectory trajectory = *plan.trajectory;
      trajectory.id = ++trajectory_id_;
      publishTrajectory(trajectory, now);
    } else {
      const bool front_end_failed = plan.goal && plan.path.status == PlanStatus::kFrontEndFailed;
      NODELET_WARN_THROTTLE(2.0, "PlannerNodelet: no trajectory (%s%s%s; goal: %s)", toString(plan.path.status),
                            front_end_failed ? ": " : "", front_end_failed ? toString(plan.path.front_end_status) : "",
                            plan.goal_reason.c_str());
    }
    publishDiagnostics(plan, start, now, trigger);
    publishVisualization(plan, now);
    return plan.ok();
  }

  // Alive and planning: the trajectory server holds when this stops for heartbeat_timeout.
  void publishHeartbeat() { heartbeat_pub_.publish(std_msgs::Empty()); }

  VehicleState startState(double time) const {
    return replanStart(executing_, *vehicle_, time, node_config_.max_tracking_error);
  }

  void onStateChange(const ros::Time& now) {
    NODELET_INFO("PlannerNodelet: %s (%s)", toString(fsm_->state()), fsm_->reason().c_str());
    if (fsm_->state() == PlannerState::kEmergencyStop || fsm_->state() == PlannerState::kHover) publishHold(now);
  }

  // Hold position: at the commanded point if a trajectory runs, else where odometry says; turn towards
  // the subject's last known position.
  void publishHold(const ros::Time& now) {
    if (!vehicle_) return;
    const std::optional<Eigen::Vector3d> look_at =
        subject_ ? std::optional<Eigen::Vector3d>(subject_->position) : std::nullopt;
    publishTrajectory(holdTrajectory(startState(now.toSec()), look_at, now.toSec(), ++trajectory_id_), now);
  }

  void publishTrajectory(const Trajectory& trajectory, const ros::Time& now) {
    active_hpe::Bspline msg = trajectoryToMsg(trajectory, node_config_.frame_id);
    msg.header.stamp = now;
    bspline_pub_.publish(msg);
    executing_ = trajectory;
  }

  // ---- safety ----
  void onSafetyTimer(const ros::TimerEvent&) {
    if (!executing_ || !fsm_->shouldPlan()) return;
    const auto map = mapping::MapRegistry::latest(node_config_.map_name);
    const ros::Time now = ros::Time::now();
    if (!map || remainsSafe(*executing_, now.toSec(), *map, planner_->config().trajectory)) return;
    NODELET_WARN_THROTTLE(1.0, "PlannerNodelet: the trajectory ahead comes closer than %.2f m to an obstacle or "
                          "leaves the observed space: replanning", planner_->config().trajectory.optimizer.min_clearance);
    if (subject_) {
      publishHeartbeat();  // a replan of its own between two of the timer's: the server waits for both
      replan(now, *map, "safety");
    }
    holdUnlessSafe(*map, now);
  }

  // The vehicle holds if the executing trajectory is no longer safe on `map`.
  void holdUnlessSafe(const mapping::MapSnapshot& map, const ros::Time& now) {
    if (remainsSafe(*executing_, now.toSec(), map, planner_->config().trajectory)) return;
    NODELET_WARN_THROTTLE(1.0, "PlannerNodelet: no safe trajectory ahead: holding");
    publishHold(now);
  }

  // ---- diagnostics and rviz ----
  void publishDiagnostics(const TrackingPlan& plan, const VehicleState& start, const ros::Time& now, const char* trigger) {
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = now;
    diagnostic_msgs::DiagnosticStatus status;
    status.name = "planner";
    status.hardware_id = "active_hpe";
    status.level = plan.ok() ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
    status.message = std::string(toString(fsm_->state())) + ": " + plan.goal_reason;
    auto add = [&status](const std::string& key, const std::string& value) {
      diagnostic_msgs::KeyValue kv;
      kv.key = key;
      kv.value = value;
      status.values.push_back(kv);
    };
    add("mode", toString(planner_->config().mode));
    add("trigger", trigger);
    add("plan_status", toString(plan.path.status));
    add("front_end_status", toString(plan.path.front_end_status));
    add("goal_ms", std::to_string(plan.goal_ms));
    add("front_end_ms", std::to_string(plan.front_end_ms));
    add("front_end_expanded", std::to_string(plan.path.front_end_expanded));
    add("goal_distance", plan.goal ? std::to_string((*plan.goal - start.position).norm()) : "none");
    // The goal itself ("x y z" in frame_id), so that a run's log shows where each replan flew to.
    add("goal", plan.goal ? std::to_string(plan.goal->x()) + " " + std::to_string(plan.goal->y()) + " " +
                                std::to_string(plan.goal->z())
                          : "none");
    add("optimization_ms", std::to_string(plan.optimization_ms));
    add("total_ms", std::to_string(plan.total_ms));
    add("total_cpu_ms", std::to_string(plan.total_cpu_ms));
    add("min_clearance", std::to_string(plan.path.min_clearance));
    add("observed_stop", plan.path.observed_stop ? std::to_string(*plan.path.observed_stop) : "none");
    if (plan.decision) add("viewpoint_rank", std::to_string(plan.decision->rank));
    array.status.push_back(status);
    diagnostics_pub_.publish(array);
  }

  void publishVisualization(const TrackingPlan& plan, const ros::Time& now) {
    if ((now - last_visualization_).toSec() < 1.0 / node_config_.visualization_rate) return;
    last_visualization_ = now;
    if (plan.trajectory && path_pub_.getNumSubscribers() > 0) {
      nav_msgs::Path path;
      path.header.frame_id = node_config_.frame_id;
      path.header.stamp = now;
      const UniformBspline& spline = plan.trajectory->position;
      for (double t = 0.0; t <= spline.duration(); t += 0.1) {
        geometry_msgs::PoseStamped pose;
        pose.header = path.header;
        const Eigen::Vector3d p = spline.evaluate(t);
        pose.pose.position.x = p.x();
        pose.pose.position.y = p.y();
        pose.pose.position.z = p.z();
        pose.pose.orientation.w = 1.0;
        path.poses.push_back(pose);
      }
      path_pub_.publish(path);
    }
    if (plan.decision && planner_->lastField() && markers_pub_.getNumSubscribers() > 0)
      markers_pub_.publish(perceptionFieldMarkers(*planner_->lastField(), &*plan.decision,
                                                  planner_->config().viewpoints.preferred_distance,
                                                  node_config_.frame_id, now));
    // At the field's centre, the height of its lowest viewpoints, below the drone, and open over the
    // keep-out around the person: the slice covers neither the drone nor the person in the top view.
    if (plan.decision && planner_->lastField() && !planner_->pesdf().empty() && pesdf_pub_.getNumSubscribers() > 0)
      pesdf_pub_.publish(pesdfSlice(planner_->pesdf(), planner_->lastField()->centre(),
                                    planner_->config().subject_keep_out, node_config_.frame_id, now));
  }

  PlannerNodeConfig node_config_;
  std::unique_ptr<TrackingPlanner> planner_;
  PlannerStateMachineConfig fsm_config_;
  std::unique_ptr<PlannerStateMachine> fsm_;
  std::optional<VehicleState> vehicle_;
  std::optional<double> odometry_stamp_;
  std::optional<SubjectState> subject_;
  std::optional<FieldObservation> field_;
  std::optional<Trajectory> executing_;
  int64_t trajectory_id_ = 0;
  ros::Time last_visualization_;
  ros::Time last_replan_tick_;
  ros::Publisher bspline_pub_, heartbeat_pub_, diagnostics_pub_, markers_pub_, pesdf_pub_, path_pub_;
  ros::Subscriber odom_sub_, subject_sub_, field_sub_, frame_ack_sub_;
  std::optional<FrameAcknowledger> acknowledger_;
  static constexpr double kFrameTolerance = 1e-6;  // s: stamps this close are the same frame's
  double field_frame_ = -1.0, map_frame_ = -1.0, planned_frame_ = -1.0;  // lockstep: frame times (s)
  ros::ServiceServer mode_srv_, weights_srv_;
  ros::Timer replan_timer_, safety_timer_;
};

}  // namespace active_hpe::planning

PLUGINLIB_EXPORT_CLASS(active_hpe::planning::PlannerNodelet, nodelet::Nodelet)
