#pragma once
// Rigid-body quadrotor: four rotors in '+' layout with first-order motor dynamics, thrust and yaw
// moment quadratic in rotor speed, linear drag; integrated with classic RK4. The model of the SO(3)
// quadrotor simulators that Fast-Planner / EGO-Planner / Auto-Filmer ship (kr_mav's so3_quadrotor).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace active_hpe::sim {

struct QuadrotorParams {
  double mass = 0.98;                                                      // kg
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d(2.64e-3, 2.64e-3, 4.96e-3);  // kg m^2, body axes
  double arm_length = 0.26;          // m, rotor axis to centre
  double thrust_coefficient = 8.98132e-9;   // N per rpm^2
  double moment_coefficient = 1.1695e-10;   // N m per rpm^2 (yaw reaction)
  double motor_time_constant = 0.02;        // s, rotor speed follows its command with this lag
  double min_rpm = 1200.0, max_rpm = 35000.0;
  double drag_coefficient = 0.1;     // N per m/s, linear in the velocity (rotor drag)
  double gravity = 9.81;             // m/s^2, along -z of world

  void validate() const;
  // Rotor speed of each rotor at which the four together carry the weight.
  double hoverRpm() const;
};

struct QuadrotorState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body
  Eigen::Vector4d rotor_rpm = Eigen::Vector4d::Zero();
};

// Collective thrust along body z (N) and body moments (N m): what a controller asks for.
struct ThrustAndMoments {
  double thrust = 0.0;
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
};

class QuadrotorDynamics {
 public:
  explicit QuadrotorDynamics(const QuadrotorParams& params = QuadrotorParams{});

  const QuadrotorParams& params() const { return params_; }
  const QuadrotorState& state() const { return state_; }
  void setState(const QuadrotorState& state);

  // Rotor speeds for the wanted thrust and moments (the inverse of the rotor model), each clamped to
  // [min_rpm, max_rpm]: when saturated the result is the nearest the rotors can do.
  Eigen::Vector4d mix(const ThrustAndMoments& wanted) const;
  // Thrust and moments the rotors make at these speeds. Rotors: 0 front (+x), 1 left (+y), 2 back,
  // 3 right; 0 and 2 spin clockwise seen from above.
  ThrustAndMoments rotorForces(const Eigen::Vector4d& rpm) const;

  void setRotorCommand(const Eigen::Vector4d& rpm);
  void setExternalForce(const Eigen::Vector3d& force_world) { external_force_ = force_world; }

  // One RK4 step of dt seconds. The ground z = 0 stops a descent (the vehicle rests on it).
  void step(double dt);

 private:
  struct Derivative;
  Derivative derivative(const QuadrotorState& s) const;
  QuadrotorState advanced(const QuadrotorState& s, const Derivative& d, double dt) const;

  QuadrotorParams params_;
  Eigen::Matrix4d rpm_squared_to_forces_;  // [thrust, Mx, My, Mz] = this * rpm^2
  Eigen::Matrix4d forces_to_rpm_squared_;
  QuadrotorState state_;
  Eigen::Vector4d rotor_command_ = Eigen::Vector4d::Zero();
  Eigen::Vector3d external_force_ = Eigen::Vector3d::Zero();
};

}  // namespace active_hpe::sim
