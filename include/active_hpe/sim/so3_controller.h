#pragma once
// Geometric tracking controller on SO(3) (Lee, Leok, McClamroch 2010; the so3_control of kr_mav that
// Fast-Planner / EGO-Planner fly with): a PD position loop with acceleration feed-forward gives the
// force vector, whose direction and the commanded yaw give the attitude set-point for a PD loop on SO(3).

#include <Eigen/Core>

#include "active_hpe/sim/quadrotor_dynamics.h"

namespace active_hpe::sim {

struct So3ControllerConfig {
  Eigen::Vector3d position_gain = Eigen::Vector3d(5.0, 5.0, 6.0);  // 1/s^2
  Eigen::Vector3d velocity_gain = Eigen::Vector3d(4.0, 4.0, 4.5);  // 1/s
  // Attitude gains in angular acceleration (scaled by the inertia), so they do not depend on the airframe.
  Eigen::Vector3d attitude_gain = Eigen::Vector3d(400.0, 400.0, 100.0);  // 1/s^2
  Eigen::Vector3d angular_rate_gain = Eigen::Vector3d(32.0, 32.0, 16.0);  // 1/s
  double max_tilt = 0.6;             // rad between the thrust axis and vertical
  double max_acceleration = 15.0;    // m/s^2, norm of the commanded acceleration without gravity

  void validate() const;
};

// What to track: quadrotor_msgs/PositionCommand's content, in world.
struct FlatOutput {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0;
};

class So3Controller {
 public:
  So3Controller(const So3ControllerConfig& config, const QuadrotorParams& params);

  ThrustAndMoments compute(const QuadrotorState& state, const FlatOutput& reference) const;

 private:
  So3ControllerConfig config_;
  QuadrotorParams params_;
};

}  // namespace active_hpe::sim
