// TrajServerNodelet: active_hpe/Bspline + heartbeat -> active_hpe/PositionCommand at a fixed rate of
// sim time, or (~command_on_odometry) one for every odometry message, stamped with it.
//   in:  ~bspline (active_hpe/Bspline), ~heartbeat (std_msgs/Empty), ~odom (nav_msgs/Odometry, only
//        with ~command_on_odometry)
//   out: ~position_cmd (active_hpe/PositionCommand; status EMPTY before the first trajectory when
//        commanding on odometry, so that every odometry message has its answer)
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Empty.h>

#include <limits>
#include <memory>

#include "active_hpe/PositionCommand.h"
#include "active_hpe/planning/bspline_msg.h"
#include "active_hpe/control/trajectory_server.h"
#include "ros_params.h"

namespace active_hpe::control {

class TrajServerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    // Single-threaded: callbacks run in arrival order, so a trajectory published before an odometry
    // message that it must answer has been taken by then.
    ros::NodeHandle& nh = getPrivateNodeHandle();
    TrajServerNodeConfig config;
    try {
      ParamReader params(nh);
      config = trajServerNodeConfigFromRos(params);
      params.refuseUnknown();
    } catch (const std::exception& error) {
      NODELET_FATAL("TrajServerNodelet: invalid parameter: %s", error.what());
      throw;
    }
    frame_id_ = config.frame_id;
    server_ = std::make_unique<TrajectoryServer>(config.server);
    command_pub_ = nh.advertise<active_hpe::PositionCommand>("position_cmd", 10);
    bspline_sub_ = nh.subscribe("bspline", 10, &TrajServerNodelet::onBspline, this);
    heartbeat_sub_ = nh.subscribe("heartbeat", 10, &TrajServerNodelet::onHeartbeat, this);
    if (config.command_on_odometry) {
      odom_sub_ = nh.subscribe("odom", 10, &TrajServerNodelet::onOdometry, this, ros::TransportHints().tcpNoDelay());
    } else {
      timer_ = nh.createTimer(ros::Duration(1.0 / config.server.command_rate), &TrajServerNodelet::onTimer, this);
    }
  }

  void onBspline(const active_hpe::Bspline::ConstPtr& msg) {
    std::string reason;
    std::optional<Trajectory> trajectory = planning::trajectoryFromMsg(*msg, &reason);
    if (!trajectory) {
      NODELET_WARN_THROTTLE(2.0, "TrajServerNodelet: dropping Bspline %ld: %s", static_cast<long>(msg->trajectory_id), reason.c_str());
      return;
    }
    if (!server_->setTrajectory(std::move(*trajectory), &reason))
      NODELET_WARN_THROTTLE(2.0, "TrajServerNodelet: ignoring Bspline: %s", reason.c_str());
  }

  void onHeartbeat(const std_msgs::Empty::ConstPtr&) { server_->onHeartbeat(ros::Time::now().toSec()); }

  void onTimer(const ros::TimerEvent&) { publishCommand(ros::Time::now(), false); }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) { publishCommand(msg->header.stamp, true); }

  // always: publish even with nothing to follow (status EMPTY), as the answer to an odometry message.
  void publishCommand(const ros::Time& time, bool always) {
    const TrajectoryStatus previous = server_->status();
    const std::optional<Command> command = server_->commandAt(time.toSec());
    if (!command) {
      if (always) command_pub_.publish(emptyMsg(time));
      return;
    }
    if (command->status == TrajectoryStatus::kHold && previous != TrajectoryStatus::kHold)
      NODELET_WARN("TrajServerNodelet: planner heartbeat lost, holding position");
    command_pub_.publish(toMsg(*command, time));
  }

  active_hpe::PositionCommand emptyMsg(const ros::Time& stamp) const {
    active_hpe::PositionCommand msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = frame_id_;
    msg.gimbal_pitch = std::numeric_limits<double>::quiet_NaN();
    msg.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_EMPTY;
    return msg;
  }

  active_hpe::PositionCommand toMsg(const Command& command, const ros::Time& stamp) const {
    active_hpe::PositionCommand msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = frame_id_;
    msg.position.x = command.position.x();
    msg.position.y = command.position.y();
    msg.position.z = command.position.z();
    msg.velocity.x = command.velocity.x();
    msg.velocity.y = command.velocity.y();
    msg.velocity.z = command.velocity.z();
    msg.acceleration.x = command.acceleration.x();
    msg.acceleration.y = command.acceleration.y();
    msg.acceleration.z = command.acceleration.z();
    msg.yaw = command.yaw;
    msg.yaw_dot = command.yaw_dot;
    msg.gimbal_pitch = command.gimbal_pitch;
    msg.trajectory_id = command.trajectory_id;
    switch (command.status) {
      case TrajectoryStatus::kEmpty: msg.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_EMPTY; break;
      case TrajectoryStatus::kReady: msg.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_READY; break;
      case TrajectoryStatus::kCompleted: msg.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_COMPLETED; break;
      case TrajectoryStatus::kHold: msg.trajectory_status = active_hpe::PositionCommand::TRAJECTORY_STATUS_HOLD; break;
    }
    return msg;
  }

  std::string frame_id_;
  std::unique_ptr<TrajectoryServer> server_;
  ros::Publisher command_pub_;
  ros::Subscriber bspline_sub_, heartbeat_sub_, odom_sub_;
  ros::Timer timer_;
};

}  // namespace active_hpe::control

PLUGINLIB_EXPORT_CLASS(active_hpe::control::TrajServerNodelet, nodelet::Nodelet)
