#include <gtest/gtest.h>

#include <cmath>

#include "active_hpe/sim/quadrotor_dynamics.h"
#include "active_hpe/sim/so3_controller.h"

namespace sim = active_hpe::sim;

namespace {

constexpr double kStep = 0.002;  // 500 Hz, as the simulator runs

sim::QuadrotorState hoverAt(const Eigen::Vector3d& position, const sim::QuadrotorParams& params) {
  sim::QuadrotorState state;
  state.position = position;
  state.rotor_rpm = Eigen::Vector4d::Constant(params.hoverRpm());
  return state;
}

// Flies the controller in closed loop for `duration`, calling reference(t) for the set-point and
// observe(t, state) after every step.
template <typename Reference, typename Observe>
void fly(sim::QuadrotorDynamics& quad, const sim::So3Controller& controller, double duration, Reference reference,
         Observe observe) {
  const int steps = static_cast<int>(std::lround(duration / kStep));
  for (int i = 0; i < steps; ++i) {
    const double t = i * kStep;
    quad.setRotorCommand(quad.mix(controller.compute(quad.state(), reference(t))));
    quad.step(kStep);
    observe(t + kStep, quad.state());
  }
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

}  // namespace

TEST(QuadrotorParams, ValidateNamesTheBadField) {
  sim::QuadrotorParams params;
  EXPECT_NO_THROW(params.validate());
  params.mass = -1.0;
  try {
    params.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos);
  }
  params = sim::QuadrotorParams{};
  params.max_rpm = 10000.0;  // cannot lift the vehicle
  EXPECT_THROW(params.validate(), std::invalid_argument);
}

TEST(QuadrotorDynamics, HoverThrustHoldsEquilibrium) {
  sim::QuadrotorDynamics quad;
  const auto& params = quad.params();
  EXPECT_NEAR(4.0 * params.thrust_coefficient * std::pow(params.hoverRpm(), 2), params.mass * params.gravity, 1e-9);
  quad.setState(hoverAt({1.0, 2.0, 3.0}, params));
  quad.setRotorCommand(Eigen::Vector4d::Constant(params.hoverRpm()));
  for (int i = 0; i < 5000; ++i) quad.step(kStep);  // 10 s
  EXPECT_NEAR((quad.state().position - Eigen::Vector3d(1.0, 2.0, 3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(quad.state().velocity.norm(), 0.0, 1e-9);
  EXPECT_NEAR(quad.state().angular_velocity.norm(), 0.0, 1e-12);
}

TEST(QuadrotorDynamics, MixerInvertsTheRotorModel) {
  sim::QuadrotorDynamics quad;
  const sim::ThrustAndMoments wanted{11.0, Eigen::Vector3d(0.05, -0.08, 0.01)};
  const sim::ThrustAndMoments made = quad.rotorForces(quad.mix(wanted));
  EXPECT_NEAR(made.thrust, wanted.thrust, 1e-9);
  EXPECT_NEAR((made.moments - wanted.moments).norm(), 0.0, 1e-9);
  // The left rotor faster than the right rolls the body about +x; front faster than back pitches it
  // nose up (-y moment); the clockwise pair (front, back) faster yaws it anticlockwise.
  const double h = quad.params().hoverRpm();
  EXPECT_GT(quad.rotorForces({h, h + 100, h, h - 100}).moments.x(), 0.0);
  EXPECT_LT(quad.rotorForces({h + 100, h, h - 100, h}).moments.y(), 0.0);
  EXPECT_GT(quad.rotorForces({h + 100, h - 100, h + 100, h - 100}).moments.z(), 0.0);
  // Saturation: asking for too much gives max_rpm.
  EXPECT_EQ(quad.mix({1000.0, Eigen::Vector3d::Zero()}), Eigen::Vector4d::Constant(quad.params().max_rpm));
}

TEST(QuadrotorDynamics, FreeFallIsExact) {
  sim::QuadrotorParams params;
  params.min_rpm = 0.0;
  params.drag_coefficient = 0.0;
  sim::QuadrotorDynamics quad(params);
  sim::QuadrotorState state;
  state.position = Eigen::Vector3d(0.0, 0.0, 20.0);
  state.velocity = Eigen::Vector3d(1.0, 0.0, 2.0);
  quad.setState(state);
  quad.setRotorCommand(Eigen::Vector4d::Zero());
  for (int i = 0; i < 500; ++i) quad.step(kStep);  // 1 s
  EXPECT_NEAR(quad.state().position.z(), 20.0 + 2.0 - 0.5 * params.gravity, 1e-9);
  EXPECT_NEAR(quad.state().position.x(), 1.0, 1e-9);
  EXPECT_NEAR(quad.state().velocity.z(), 2.0 - params.gravity, 1e-9);
}

TEST(QuadrotorDynamics, TorqueFreeSpinConservesEnergyAndMomentum) {
  sim::QuadrotorDynamics quad;
  auto state = hoverAt({0.0, 0.0, 100.0}, quad.params());
  state.angular_velocity = Eigen::Vector3d(1.0, 0.5, 2.0);
  quad.setState(state);
  const Eigen::Vector3d inertia = quad.params().inertia_diagonal;
  auto energy = [&](const sim::QuadrotorState& s) { return 0.5 * s.angular_velocity.dot(inertia.cwiseProduct(s.angular_velocity)); };
  auto momentum = [&](const sim::QuadrotorState& s) { return Eigen::Vector3d(s.orientation * inertia.cwiseProduct(s.angular_velocity)); };
  const double e0 = energy(quad.state());
  const Eigen::Vector3d l0 = momentum(quad.state());
  for (int i = 0; i < 1000; ++i) quad.step(kStep);
  EXPECT_NEAR(energy(quad.state()) / e0, 1.0, 1e-8);
  EXPECT_NEAR((momentum(quad.state()) - l0).norm() / l0.norm(), 0.0, 1e-8);
}

TEST(QuadrotorDynamics, DragGivesTheTerminalVelocity) {
  sim::QuadrotorDynamics quad;
  quad.setState(hoverAt({0.0, 0.0, 5.0}, quad.params()));
  quad.setRotorCommand(Eigen::Vector4d::Constant(quad.params().hoverRpm()));
  quad.setExternalForce(Eigen::Vector3d(0.3, 0.0, 0.0));  // a steady wind
  for (int i = 0; i < 100000; ++i) quad.step(kStep);  // 200 s, ~20 time constants m / c
  EXPECT_NEAR(quad.state().velocity.x(), 0.3 / quad.params().drag_coefficient, 1e-6);
  EXPECT_NEAR(quad.state().position.z(), 5.0, 1e-6);
}

TEST(QuadrotorDynamics, RestsOnTheGround) {
  sim::QuadrotorDynamics quad;
  quad.setState(hoverAt({0.0, 0.0, 0.5}, quad.params()));
  quad.setRotorCommand(Eigen::Vector4d::Zero());  // clamped to min_rpm: falls
  for (int i = 0; i < 1000; ++i) quad.step(kStep);
  EXPECT_EQ(quad.state().position.z(), 0.0);
  EXPECT_EQ(quad.state().velocity.norm(), 0.0);
}

TEST(So3Controller, HoldsAHover) {
  sim::QuadrotorDynamics quad;
  const sim::So3Controller controller(sim::So3ControllerConfig{}, quad.params());
  quad.setState(hoverAt({0.0, 0.0, 1.5}, quad.params()));
  sim::FlatOutput hover;
  hover.position = Eigen::Vector3d(0.0, 0.0, 1.5);
  double worst = 0.0;
  fly(quad, controller, 5.0, [&](double) { return hover; },
      [&](double, const sim::QuadrotorState& s) { worst = std::max(worst, (s.position - hover.position).norm()); });
  EXPECT_LT(worst, 1e-6);
}

TEST(So3Controller, FollowsAStepWithinBounds) {
  sim::QuadrotorDynamics quad;
  const sim::So3Controller controller(sim::So3ControllerConfig{}, quad.params());
  quad.setState(hoverAt({0.0, 0.0, 2.0}, quad.params()));
  sim::FlatOutput target;
  target.position = Eigen::Vector3d(1.0, -1.0, 2.5);
  target.yaw = 0.5;
  double max_overshoot = 0.0, max_tilt = 0.0;
  Eigen::Vector3d error_at_2s = Eigen::Vector3d::Constant(1e9);
  fly(quad, controller, 4.0, [&](double) { return target; }, [&](double t, const sim::QuadrotorState& s) {
    // Overshoot: how far past the target along the step direction.
    const Eigen::Vector3d direction = Eigen::Vector3d(1.0, -1.0, 0.5).normalized();
    max_overshoot = std::max(max_overshoot, (s.position - target.position).dot(direction));
    max_tilt = std::max(max_tilt, std::acos(std::clamp((s.orientation * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)));
    if (std::abs(t - 2.0) < 1e-9) error_at_2s = s.position - target.position;
  });
  EXPECT_LT(error_at_2s.norm(), 0.1);
  EXPECT_LT((quad.state().position - target.position).norm(), 0.01);
  EXPECT_LT(max_overshoot, 0.15);
  EXPECT_LT(max_tilt, 0.6 + 0.05);  // the tilt limit (plus the attitude loop's lag)
  EXPECT_NEAR(yawOf(quad.state().orientation), 0.5, 0.01);
}

TEST(So3Controller, TracksACircleWithBoundedError) {
  sim::QuadrotorDynamics quad;
  const sim::So3Controller controller(sim::So3ControllerConfig{}, quad.params());
  const double radius = 3.0, rate = 1.0, height = 2.0;  // 3 m/s, 3 m/s^2 centripetal
  auto reference = [&](double t) {
    sim::FlatOutput r;
    r.position = Eigen::Vector3d(radius * std::cos(rate * t), radius * std::sin(rate * t), height);
    r.velocity = radius * rate * Eigen::Vector3d(-std::sin(rate * t), std::cos(rate * t), 0.0);
    r.acceleration = -radius * rate * rate * Eigen::Vector3d(std::cos(rate * t), std::sin(rate * t), 0.0);
    r.yaw = rate * t + M_PI;  // facing the centre, like a drone filming a subject
    r.yaw_rate = rate;
    return r;
  };
  auto start = hoverAt(reference(0.0).position, quad.params());
  start.velocity = reference(0.0).velocity;
  start.orientation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
  quad.setState(start);
  double worst = 0.0, worst_yaw = 0.0;
  fly(quad, controller, 4.0 * M_PI, reference, [&](double t, const sim::QuadrotorState& s) {
    if (t < 1.0) return;  // the start transient: the initial attitude has no centripetal tilt
    worst = std::max(worst, (s.position - reference(t).position).norm());
    worst_yaw = std::max(worst_yaw, std::abs(std::remainder(yawOf(s.orientation) - reference(t).yaw, 2.0 * M_PI)));
  });
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(worst_yaw, 0.05);
}

TEST(So3ControllerConfig, ValidateNamesTheBadField) {
  sim::So3ControllerConfig config;
  config.max_tilt = 2.0;
  try {
    config.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_tilt"), std::string::npos);
  }
  config = sim::So3ControllerConfig{};
  config.velocity_gain.y() = 0.0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}
