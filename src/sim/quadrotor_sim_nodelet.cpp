// QuadrotorSimNodelet: wires the quadrotor dynamics, the SO(3) controller, the gimbal and the sim clock
// to ROS. It owns simulated time: a wall timer steps the physics and publishes /clock, so every other
// node runs on sim time (use_sim_time) however fast the machine is.

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/Header.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "active_hpe/HumanState.h"
#include "active_hpe/PositionCommand.h"
#include "active_hpe/sim/forest_world.h"
#include "active_hpe/sim/gimbal.h"
#include "active_hpe/sim/quadrotor_dynamics.h"
#include "active_hpe/sim/sim_clock.h"
#include "active_hpe/sim/so3_controller.h"
#include "active_hpe/sim/world_description.h"
#include "ros_params.h"
#include "sim_markers.h"

namespace active_hpe::sim {
namespace {

bool finite(const geometry_msgs::Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool finite(const geometry_msgs::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

constexpr size_t kSubjectStatesKept = 64;  // ~2 s of /human/state at 30 Hz

}  // namespace

class QuadrotorSimNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle nh = getNodeHandle();
    ros::NodeHandle pnh = getPrivateNodeHandle();
    try {
      ParamReader params(pnh);
      settings_ = loadSimNodeSettings(params);
      params.refuseUnknown();
      if (!settings_.world_file.empty()) world_ = readWorldDescription(settings_.world_file);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
    forest_ = world_.forest();
    dynamics_ = std::make_unique<QuadrotorDynamics>(settings_.quadrotor);
    controller_ = std::make_unique<So3Controller>(settings_.controller, settings_.quadrotor);

    // The explicit pose, else the world's free start, else 1 m above the origin of an empty world.
    const Eigen::Vector4d start = settings_.initial_pose.value_or(
        settings_.world_file.empty() ? Eigen::Vector4d(0.0, 0.0, 1.0, 0.0) : world_.drone_start);
    QuadrotorState state;
    state.position = start.head<3>();
    state.orientation = Eigen::AngleAxisd(start[3], Eigen::Vector3d::UnitZ());
    state.rotor_rpm = Eigen::Vector4d::Constant(settings_.quadrotor.hoverRpm());
    dynamics_->setState(state);
    gimbal_ = Gimbal(settings_.gimbal, 0.0, start[3]);
    // Until a command arrives: hover where it starts.
    reference_.position = state.position;
    reference_.yaw = start[3];

    // Latched: a node that starts while sim time is held (lockstep) still learns the time.
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10, /*latch=*/true);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("sim/odom", 10);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("sim/markers", 2);
    world_marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("sim/world_markers", 1, /*latch=*/true);
    world_marker_pub_.publish(worldMarkers(world_, settings_.world_frame));
    command_sub_ = nh.subscribe("sim/position_cmd", 10, &QuadrotorSimNodelet::onCommand, this,
                                ros::TransportHints().tcpNoDelay());
    human_sub_ = nh.subscribe("human/state", 10, &QuadrotorSimNodelet::onHuman, this);
    ack_sub_ = nh.subscribe("sim/frame_ack", 10, &QuadrotorSimNodelet::onFrameAck, this,
                            ros::TransportHints().tcpNoDelay());

    clock_ = std::make_unique<SimClock>(settings_.clock, ros::WallTime::now().toSec());
    // Time 0, latched: nodes of an earlier run (a restarted simulator) learn that time went back, and
    // in lockstep say they are ready for it.
    rosgraph_msgs::Clock zero;
    clock_pub_.publish(zero);
    odom_every_ = std::max<int64_t>(1, std::llround(1.0 / (settings_.odom_rate * settings_.clock.step)));
    markers_every_ = std::max<int64_t>(1, std::llround(1.0 / (settings_.marker_rate * settings_.clock.step)));
    // Wall time, not sim time: this timer is what makes sim time advance.
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / settings_.tick_rate), &QuadrotorSimNodelet::onTick, this);
    NODELET_INFO("quadrotor sim: world '%s' (%zu trunks), start (%.2f, %.2f, %.2f), real-time factor %.2f%s",
                 world_.world.c_str(), world_.trunks.size(), start[0], start[1], start[2],
                 settings_.clock.real_time_factor, settings_.clock.lockstep ? ", lockstep" : "");
  }

  void onCommand(const active_hpe::PositionCommand::ConstPtr& msg) {
    // Whatever it holds, a command stamped with a held time releases it (lockstep).
    clock_->acknowledgeCommand(msg->header.stamp.toSec());
    acceptCommand(msg);
    stepIfReleased();
  }

  // Lockstep: the acknowledgement or command that releases a hold steps the simulation at once,
  // not at the next tick of the wall timer (every odometry step waits for a command, so ticks would
  // add up). The callbacks and the timer share one single-threaded queue.
  void stepIfReleased() {
    if (settings_.clock.lockstep) step();
  }

  void acceptCommand(const active_hpe::PositionCommand::ConstPtr& msg) {
    if (msg->trajectory_status == active_hpe::PositionCommand::TRAJECTORY_STATUS_EMPTY) return;  // nothing to follow yet
    if (!finite(msg->position) || !finite(msg->velocity) || !finite(msg->acceleration) || !std::isfinite(msg->yaw) ||
        !std::isfinite(msg->yaw_dot)) {
      NODELET_WARN_THROTTLE(1.0, "dropping a PositionCommand with a non-finite field");
      return;
    }
    // Awaited commands take effect at the step they were computed for, however late they came.
    if (awaitsCommands()) {
      if (!pending_command_ || msg->header.stamp >= pending_command_->header.stamp) pending_command_ = msg;
      return;
    }
    follow(*msg);
  }

  bool awaitsCommands() const { return settings_.clock.lockstep && settings_.clock.command_period > 0.0; }

  void follow(const active_hpe::PositionCommand& msg) {
    reference_.position = Eigen::Vector3d(msg.position.x, msg.position.y, msg.position.z);
    reference_.velocity = Eigen::Vector3d(msg.velocity.x, msg.velocity.y, msg.velocity.z);
    reference_.acceleration = Eigen::Vector3d(msg.acceleration.x, msg.acceleration.y, msg.acceleration.z);
    reference_.yaw = msg.yaw;
    reference_.yaw_rate = msg.yaw_dot;
    // NaN means: keep the subject centred.
    commanded_pitch_ = std::isfinite(msg.gimbal_pitch) ? std::optional<double>(msg.gimbal_pitch) : std::nullopt;
  }

  void onHuman(const active_hpe::HumanState::ConstPtr& msg) {
    if (!finite(msg->root.position)) {
      NODELET_WARN_THROTTLE(1.0, "dropping a HumanState with a non-finite root position");
      return;
    }
    if (!finite(msg->velocity)) {
      NODELET_WARN_THROTTLE(1.0, "dropping a HumanState with a non-finite velocity");
      return;
    }
    SubjectSample sample;
    sample.stamp = msg->header.stamp.toSec();
    sample.position = Eigen::Vector3d(msg->root.position.x, msg->root.position.y,
                                      msg->root.position.z + settings_.subject_target_height);
    sample.velocity = Eigen::Vector3d(msg->velocity.x, msg->velocity.y, msg->velocity.z);
    subject_states_.push_back(sample);
    while (subject_states_.size() > kSubjectStatesKept) subject_states_.pop_front();
    // The person's state of this time has arrived (an acknowledger only when listed).
    clock_->acknowledge(human_sub_.getTopic(), sample.stamp);
    stepIfReleased();
  }

  void onFrameAck(const std_msgs::Header::ConstPtr& msg) {
    if (!clock_->acknowledge(msg->frame_id, msg->stamp.toSec()) && settings_.clock.lockstep)
      NODELET_WARN_THROTTLE(5.0, "lockstep: ignoring an acknowledgement from '%s', which is not one of clock/acknowledgers (%s)",
                            msg->frame_id.c_str(), joined(settings_.clock.acknowledgers).c_str());
    stepIfReleased();
  }

  // The subject the gimbal aims at, at sim time `time`: the person as of the latest camera frame (in
  // lockstep that frame waited for their state, when /human/state is one of the acknowledgers), moved
  // on with their velocity.
  std::optional<Eigen::Vector3d> subjectAt(double time) const {
    const double frame_time = std::floor(time / settings_.clock.frame_period + 1e-6) * settings_.clock.frame_period;
    for (auto it = subject_states_.rbegin(); it != subject_states_.rend(); ++it) {
      if (it->stamp <= frame_time + 1e-6) return it->position + it->velocity * (time - it->stamp);
    }
    return std::nullopt;
  }

  void onTick(const ros::WallTimerEvent&) { step(); }

  // Takes the physics steps due now and publishes what they produced.
  void step() {
    const bool started = clock_->started();
    const int due = clock_->stepsDue(ros::WallTime::now().toSec());
    if (!clock_->started()) {
      NODELET_INFO_THROTTLE(5.0, "lockstep: holding time 0 until every acknowledger is ready; waiting for %s",
                            joined(clock_->unacknowledged()).c_str());
      return;
    }
    if (!started && !clock_->startedWithout().empty())
      NODELET_WARN("lockstep: started after clock/startup_timeout without %s", joined(clock_->startedWithout()).c_str());
    if (due == 0) return;
    const double dt = settings_.clock.step;
    bool publish_markers = false;
    for (int i = 0; i < due; ++i) {
      // At an odometry step, the command that answers it (the one the clock was held for).
      if (pending_command_ && clock_->steps() % odom_every_ == 0 &&
          pending_command_->header.stamp.toSec() <= clock_->time() + 1e-6) {
        follow(*pending_command_);
        pending_command_.reset();
      }
      const QuadrotorState& state = dynamics_->state();
      dynamics_->setRotorCommand(dynamics_->mix(controller_->compute(state, reference_)));
      const Eigen::Vector2d target = gimbalTarget(state, subjectAt(clock_->time()));
      gimbal_.step(target[0], target[1], dt);
      dynamics_->step(dt);
      clock_->advance(1);
      // Odometry at its exact sim-time rate, even when one tick takes many steps.
      if (clock_->steps() % odom_every_ == 0) publishState(ros::Time(clock_->time()));
      publish_markers |= clock_->steps() % markers_every_ == 0;
    }
    if (clock_->timeouts() > reported_timeouts_) {
      reported_timeouts_ = clock_->timeouts();
      NODELET_WARN_THROTTLE(5.0, "lockstep: %ld camera frames went unacknowledged on sim/frame_ack within %.1f s",
                            static_cast<long>(reported_timeouts_), settings_.clock.ack_timeout);
    }
    if (clock_->commandTimeouts() > reported_command_timeouts_) {
      reported_command_timeouts_ = clock_->commandTimeouts();
      NODELET_WARN_THROTTLE(5.0, "lockstep: %ld odometry steps went without their position command within %.1f s",
                            static_cast<long>(reported_command_timeouts_), settings_.clock.ack_timeout);
    }
    const ros::Time now(clock_->time());
    // Held for a camera frame: tf must already reach the frame's time, or the camera cannot render it.
    if (clock_->atFrameBoundary() && clock_->steps() % odom_every_ != 0) publishState(now);
    rosgraph_msgs::Clock clock;
    clock.clock = now;
    clock_pub_.publish(clock);
    if (publish_markers) publishMarkers(now);
  }

  // (pitch, pan): the commanded pitch, else straight at the subject; the pan at the subject (the
  // gimbal tracks it, as a film drone's does). Without a subject the pitch holds and the pan follows
  // the body's yaw.
  Eigen::Vector2d gimbalTarget(const QuadrotorState& state, const std::optional<Eigen::Vector3d>& subject) const {
    if (!subject) {
      const Eigen::Vector3d forward = state.orientation * Eigen::Vector3d::UnitX();
      return Eigen::Vector2d(commanded_pitch_.value_or(std::nan("")), std::atan2(forward.y(), forward.x()));
    }
    const Eigen::Vector3d camera = state.position + state.orientation * settings_.gimbal.mount_offset;
    return Eigen::Vector2d(commanded_pitch_.value_or(pitchToward(camera, *subject)), yawToward(camera, *subject));
  }

  void publishState(const ros::Time& now) {
    const QuadrotorState& s = dynamics_->state();
    nav_msgs::Odometry odom;
    odom.header.stamp = now;
    odom.header.frame_id = settings_.world_frame;
    odom.child_frame_id = settings_.body_frame;
    const Eigen::Isometry3d T_world_body = Eigen::Translation3d(s.position) * s.orientation;
    odom.pose.pose = tf2::toMsg(T_world_body);
    // Linear velocity in WORLD axes (as the Fast-Planner / EGO-Planner simulators publish and their
    // planners read it); angular velocity in body axes.
    tf2::toMsg(s.velocity, odom.twist.twist.linear);
    tf2::toMsg(s.angular_velocity, odom.twist.twist.angular);
    odom_pub_.publish(odom);

    geometry_msgs::TransformStamped body = tf2::eigenToTransform(T_world_body);
    body.header = odom.header;
    body.child_frame_id = settings_.body_frame;
    geometry_msgs::TransformStamped camera = tf2::eigenToTransform(gimbal_.cameraInBody(s.orientation));
    camera.header.stamp = now;
    camera.header.frame_id = settings_.body_frame;
    camera.child_frame_id = settings_.camera_frame;
    Eigen::Isometry3d depth_in_body = Eigen::Isometry3d::Identity();
    depth_in_body.translation() = settings_.depth_mount_offset;
    depth_in_body.linear() = levelOpticalRotation(0.0, settings_.depth_mount_pitch);
    geometry_msgs::TransformStamped depth = tf2::eigenToTransform(depth_in_body);
    depth.header = camera.header;
    depth.child_frame_id = settings_.depth_camera_frame;
    tf_broadcaster_.sendTransform({body, camera, depth});

    if (forest_.distanceToObstacles(s.position) < settings_.collision_radius) {
      NODELET_WARN_THROTTLE(1.0, "the drone hits an obstacle at (%.2f, %.2f, %.2f)", s.position.x(), s.position.y(),
                            s.position.z());
    }
  }

  void publishMarkers(const ros::Time& now) {
    visualization_msgs::MarkerArray markers =
        droneMarkers(settings_.body_frame, settings_.quadrotor.arm_length, now);
    markers.markers.push_back(frustumMarker(settings_.camera, settings_.frustum_depth, settings_.camera_frame, now));
    marker_pub_.publish(markers);
  }

  SimNodeSettings settings_;
  WorldDescription world_;
  ForestWorld forest_{std::vector<Trunk>{}};
  std::unique_ptr<QuadrotorDynamics> dynamics_;
  std::unique_ptr<So3Controller> controller_;
  Gimbal gimbal_;
  std::unique_ptr<SimClock> clock_;
  FlatOutput reference_;
  active_hpe::PositionCommand::ConstPtr pending_command_;  // awaited, to follow from its own step on
  std::optional<double> commanded_pitch_;
  struct SubjectSample {
    double stamp = 0.0;
    Eigen::Vector3d position, velocity;  // the gimbal's aim point (above the root) and its velocity
  };
  std::deque<SubjectSample> subject_states_;
  int64_t odom_every_ = 1, markers_every_ = 1;
  int64_t reported_timeouts_ = 0, reported_command_timeouts_ = 0;

  ros::Publisher clock_pub_, odom_pub_, marker_pub_, world_marker_pub_;
  ros::Subscriber command_sub_, human_sub_, ack_sub_;
  ros::WallTimer timer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
};

}  // namespace active_hpe::sim

PLUGINLIB_EXPORT_CLASS(active_hpe::sim::QuadrotorSimNodelet, nodelet::Nodelet)
