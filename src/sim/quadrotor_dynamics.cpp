#include "active_hpe/sim/quadrotor_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::sim {
namespace {

void require(bool condition, const std::string& field, const std::string& what, double value) {
  if (!condition) {
    throw std::invalid_argument("QuadrotorParams." + field + " " + what + ", got " + std::to_string(value));
  }
}

Eigen::Quaterniond pureQuaternion(const Eigen::Vector3d& v) { return Eigen::Quaterniond(0.0, v.x(), v.y(), v.z()); }

}  // namespace

void QuadrotorParams::validate() const {
  require(std::isfinite(mass) && mass > 0.0, "mass", "must be > 0", mass);
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(inertia_diagonal[i]) && inertia_diagonal[i] > 0.0, "inertia_diagonal", "must be > 0",
            inertia_diagonal[i]);
  }
  require(std::isfinite(arm_length) && arm_length > 0.0, "arm_length", "must be > 0", arm_length);
  require(std::isfinite(thrust_coefficient) && thrust_coefficient > 0.0, "thrust_coefficient", "must be > 0",
          thrust_coefficient);
  require(std::isfinite(moment_coefficient) && moment_coefficient > 0.0, "moment_coefficient", "must be > 0",
          moment_coefficient);
  require(std::isfinite(motor_time_constant) && motor_time_constant > 0.0, "motor_time_constant", "must be > 0",
          motor_time_constant);
  require(std::isfinite(min_rpm) && min_rpm >= 0.0, "min_rpm", "must be >= 0", min_rpm);
  require(std::isfinite(max_rpm) && max_rpm > min_rpm, "max_rpm", "must be > min_rpm", max_rpm);
  require(std::isfinite(drag_coefficient) && drag_coefficient >= 0.0, "drag_coefficient", "must be >= 0",
          drag_coefficient);
  require(std::isfinite(gravity) && gravity > 0.0, "gravity", "must be > 0", gravity);
  require(hoverRpm() < max_rpm, "max_rpm", "must exceed the hover rotor speed", max_rpm);
}

double QuadrotorParams::hoverRpm() const { return std::sqrt(mass * gravity / (4.0 * thrust_coefficient)); }

struct QuadrotorDynamics::Derivative {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  Eigen::Quaterniond orientation;  // not unit: the time derivative of the quaternion's coefficients
  Eigen::Vector3d angular_velocity;
  Eigen::Vector4d rotor_rpm;
};

QuadrotorDynamics::QuadrotorDynamics(const QuadrotorParams& params) : params_(params) {
  params_.validate();
  const double kf = params_.thrust_coefficient, km = params_.moment_coefficient, arm = params_.arm_length;
  // Rotor i at angle i * 90 deg; a rotor at r pushing up by f makes the moment r x (0, 0, f).
  rpm_squared_to_forces_ << kf, kf, kf, kf,        //
      0.0, kf * arm, 0.0, -kf * arm,               // Mx: left minus right
      -kf * arm, 0.0, kf * arm, 0.0,               // My: back minus front
      km, -km, km, -km;                            // Mz: the clockwise pair turns the body anticlockwise
  forces_to_rpm_squared_ = rpm_squared_to_forces_.inverse();
  const double hover = params_.hoverRpm();
  state_.rotor_rpm = Eigen::Vector4d::Constant(hover);
  rotor_command_ = state_.rotor_rpm;
}

void QuadrotorDynamics::setState(const QuadrotorState& state) {
  state_ = state;
  state_.orientation.normalize();
}

Eigen::Vector4d QuadrotorDynamics::mix(const ThrustAndMoments& wanted) const {
  const Eigen::Vector4d squared = forces_to_rpm_squared_ * Eigen::Vector4d(wanted.thrust, wanted.moments.x(),
                                                                          wanted.moments.y(), wanted.moments.z());
  Eigen::Vector4d rpm;
  for (int i = 0; i < 4; ++i) rpm[i] = std::clamp(std::sqrt(std::max(squared[i], 0.0)), params_.min_rpm, params_.max_rpm);
  return rpm;
}

ThrustAndMoments QuadrotorDynamics::rotorForces(const Eigen::Vector4d& rpm) const {
  const Eigen::Vector4d forces = rpm_squared_to_forces_ * rpm.cwiseAbs2();
  return {forces[0], forces.tail<3>()};
}

void QuadrotorDynamics::setRotorCommand(const Eigen::Vector4d& rpm) {
  for (int i = 0; i < 4; ++i) rotor_command_[i] = std::clamp(rpm[i], params_.min_rpm, params_.max_rpm);
}

QuadrotorDynamics::Derivative QuadrotorDynamics::derivative(const QuadrotorState& s) const {
  const ThrustAndMoments forces = rotorForces(s.rotor_rpm);
  const Eigen::Matrix3d rotation = s.orientation.normalized().toRotationMatrix();
  const Eigen::Vector3d& inertia = params_.inertia_diagonal;
  const Eigen::Vector3d& w = s.angular_velocity;

  Derivative d;
  d.position = s.velocity;
  d.velocity = (rotation.col(2) * forces.thrust - params_.drag_coefficient * s.velocity + external_force_) / params_.mass -
               Eigen::Vector3d(0.0, 0.0, params_.gravity);
  d.orientation.coeffs() = 0.5 * (s.orientation * pureQuaternion(w)).coeffs();
  d.angular_velocity = (forces.moments - w.cross(inertia.cwiseProduct(w))).cwiseQuotient(inertia);
  d.rotor_rpm = (rotor_command_ - s.rotor_rpm) / params_.motor_time_constant;
  return d;
}

QuadrotorState QuadrotorDynamics::advanced(const QuadrotorState& s, const Derivative& d, double dt) const {
  QuadrotorState next;
  next.position = s.position + dt * d.position;
  next.velocity = s.velocity + dt * d.velocity;
  next.orientation.coeffs() = s.orientation.coeffs() + dt * d.orientation.coeffs();
  next.angular_velocity = s.angular_velocity + dt * d.angular_velocity;
  next.rotor_rpm = s.rotor_rpm + dt * d.rotor_rpm;
  return next;
}

void QuadrotorDynamics::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("QuadrotorDynamics::step: dt must be > 0");
  const Derivative k1 = derivative(state_);
  const Derivative k2 = derivative(advanced(state_, k1, 0.5 * dt));
  const Derivative k3 = derivative(advanced(state_, k2, 0.5 * dt));
  const Derivative k4 = derivative(advanced(state_, k3, dt));
  Derivative sum;
  sum.position = (k1.position + 2.0 * k2.position + 2.0 * k3.position + k4.position) / 6.0;
  sum.velocity = (k1.velocity + 2.0 * k2.velocity + 2.0 * k3.velocity + k4.velocity) / 6.0;
  sum.orientation.coeffs() = (k1.orientation.coeffs() + 2.0 * k2.orientation.coeffs() + 2.0 * k3.orientation.coeffs() +
                              k4.orientation.coeffs()) / 6.0;
  sum.angular_velocity =
      (k1.angular_velocity + 2.0 * k2.angular_velocity + 2.0 * k3.angular_velocity + k4.angular_velocity) / 6.0;
  sum.rotor_rpm = (k1.rotor_rpm + 2.0 * k2.rotor_rpm + 2.0 * k3.rotor_rpm + k4.rotor_rpm) / 6.0;
  state_ = advanced(state_, sum, dt);
  state_.orientation.normalize();

  // Ground contact: no sinking, and while pressed onto the ground no sliding or spinning either.
  if (state_.position.z() < 0.0) {
    state_.position.z() = 0.0;
    if (state_.velocity.z() < 0.0) state_.velocity = Eigen::Vector3d::Zero();
    state_.angular_velocity = Eigen::Vector3d::Zero();
  }
}

}  // namespace active_hpe::sim
