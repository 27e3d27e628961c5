// Benchmark of the simulator's libraries on one core (scripts/benchmark_sim pins it with taskset):
// closed-loop dynamics steps (SO(3) controller + mixer + RK4) and the ray-cast depth frames of a world
// (the reference renderer of the tests and the mapping benchmarks; the camera simulator renders with GL).

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "active_hpe/sim/gimbal.h"
#include "active_hpe/sim/quadrotor_dynamics.h"
#include "active_hpe/sim/so3_controller.h"
#include "active_hpe/sim/world_description.h"

namespace sim = active_hpe::sim;
using Clock = std::chrono::steady_clock;

namespace {

struct Percentiles {
  double median, p95, p99;
};

Percentiles percentiles(std::vector<double> samples) {
  std::sort(samples.begin(), samples.end());
  auto at = [&](double q) { return samples[static_cast<size_t>(q * (samples.size() - 1))]; };
  return {at(0.5), at(0.95), at(0.99)};
}

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Per-step time (s) of the closed loop, measured over batches of steps to keep the clock's cost out.
std::vector<double> benchmarkDynamics(int batches, int steps_per_batch) {
  sim::QuadrotorDynamics quad;
  const sim::So3Controller controller(sim::So3ControllerConfig{}, quad.params());
  sim::QuadrotorState start;
  start.position = Eigen::Vector3d(0, 0, 2);
  start.rotor_rpm = Eigen::Vector4d::Constant(quad.params().hoverRpm());
  quad.setState(start);
  std::vector<double> per_step;
  double t = 0.0;
  for (int b = 0; b < batches; ++b) {
    const auto begin = Clock::now();
    for (int i = 0; i < steps_per_batch; ++i, t += 0.002) {
      sim::FlatOutput reference;  // a circle, so the controller works for its living
      reference.position = Eigen::Vector3d(3 * std::cos(t), 3 * std::sin(t), 2);
      reference.velocity = Eigen::Vector3d(-3 * std::sin(t), 3 * std::cos(t), 0);
      reference.acceleration = Eigen::Vector3d(-3 * std::cos(t), -3 * std::sin(t), 0);
      reference.yaw = t;
      quad.setRotorCommand(quad.mix(controller.compute(quad.state(), reference)));
      quad.step(0.002);
    }
    per_step.push_back(secondsSince(begin) / steps_per_batch);
  }
  return per_step;
}

std::vector<double> benchmarkDepth(const sim::WorldDescription& world, int frames) {
  const sim::ForestWorld forest = world.forest();
  const active_hpe::PinholeCamera camera;  // 640 x 480, D435-like
  std::vector<double> per_frame;
  for (int f = 0; f < frames; ++f) {
    // Circle the person at the drone's start distance, looking at them.
    const double azimuth = 2.0 * M_PI * f / frames;
    const double distance = world.drone_start.head<2>().norm();
    const Eigen::Quaterniond body(Eigen::AngleAxisd(azimuth + M_PI, Eigen::Vector3d::UnitZ()));
    const sim::Gimbal gimbal(sim::GimbalConfig{}, 0.2, azimuth + M_PI);
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.linear() = body.toRotationMatrix();
    T_world_body.translation() = Eigen::Vector3d(distance * std::cos(azimuth), distance * std::sin(azimuth), world.drone_start[2]);
    const Eigen::Isometry3d T_world_camera = T_world_body * gimbal.cameraInBody(body);
    const auto begin = Clock::now();
    const cv::Mat depth = forest.renderDepth(camera, T_world_camera, 10.0);
    per_frame.push_back(secondsSince(begin));
    if (depth.empty()) std::abort();
  }
  return per_frame;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench_sim WORLD_YAML (e.g. config/worlds/dense/world.yaml)\n");
    return 2;
  }
  cv::setNumThreads(1);  // one core, as the budgets are stated
  const sim::WorldDescription world = sim::readWorldDescription(argv[1]);

  const auto step = percentiles(benchmarkDynamics(400, 500));
  std::printf("dynamics step (SO(3) control + mixer + RK4), us: median %.3f  p95 %.3f  p99 %.3f  -> %.0f steps/s\n",
              1e6 * step.median, 1e6 * step.p95, 1e6 * step.p99, 1.0 / step.median);

  const auto depth = percentiles(benchmarkDepth(world, 60));
  std::printf("ray-cast depth frame 640x480, ForestWorld::renderDepth (%s world, %zu trunks, %zu canopies), ms: median %.2f  p95 %.2f  p99 %.2f\n",
              world.world.c_str(), world.trunks.size(), world.canopies.size(), 1e3 * depth.median, 1e3 * depth.p95,
              1e3 * depth.p99);

  // One sim second = 500 physics steps; the camera (camera_sim_node) is measured by scripts/benchmark_sim.
  std::printf("real-time factor of the physics alone on one core: %.0fx\n", 1.0 / (500.0 * step.median));
  return 0;
}
