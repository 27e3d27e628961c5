#include "active_hpe/planning/double_integrator_obvp.h"

#include <algorithm>
#include <cmath>

namespace active_hpe::planning {

namespace {

// The largest real root of x^3 + A x^2 + B x + C = 0 (Cardano; trigonometric with three roots).
double largestCubicRoot(double A, double B, double C) {
  const double p = B - A * A / 3.0;
  const double q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C;
  const double discriminant = q * q / 4.0 + p * p * p / 27.0;
  double x;
  if (discriminant > 0.0) {
    const double root = std::sqrt(discriminant);
    x = std::cbrt(-q / 2.0 + root) + std::cbrt(-q / 2.0 - root);
  } else if (p < 0.0) {
    const double argument = std::clamp(3.0 * q / (2.0 * p) * std::sqrt(-3.0 / p), -1.0, 1.0);
    x = 2.0 * std::sqrt(-p / 3.0) * std::cos(std::acos(argument) / 3.0);
  } else {
    x = std::cbrt(-q);  // p = 0 and q = 0 or tiny: a triple root
  }
  return x - A / 3.0;
}

// Real roots of y^2 + b y + c = 0 appended to roots.
void appendQuadraticRoots(double b, double c, double* roots, int* count) {
  const double discriminant = b * b - 4.0 * c;
  if (discriminant < 0.0) return;
  const double root = std::sqrt(discriminant);
  roots[(*count)++] = (-b + root) / 2.0;
  roots[(*count)++] = (-b - root) / 2.0;
}

struct ObvpCoefficients {
  double c1, c2, c3;
};

ObvpCoefficients coefficients(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                              const Eigen::Vector3d& v1) {
  const Eigen::Vector3d d = p1 - p0;
  return {4.0 * (v0.squaredNorm() + v0.dot(v1) + v1.squaredNorm()), -12.0 * d.dot(v0 + v1), 12.0 * d.squaredNorm()};
}

double costAt(const ObvpCoefficients& k, double time_weight, double t) {
  return k.c3 / (t * t * t) + k.c2 / (t * t) + k.c1 / t + time_weight * t;
}

}  // namespace

int solveDepressedQuartic(double a, double b, double c, double roots[4]) {
  int count = 0;
  const double scale = 1.0 + std::fabs(a) + std::fabs(c);
  if (std::fabs(b) <= 1e-12 * scale) {  // biquadratic: z = y^2
    double z[2];
    int z_count = 0;
    appendQuadraticRoots(a, c, z, &z_count);
    for (int i = 0; i < z_count; ++i) {
      if (z[i] < 0.0) continue;
      roots[count++] = std::sqrt(z[i]);
      roots[count++] = -std::sqrt(z[i]);
    }
    return count;
  }
  // Ferrari: (y^2 + a/2 + m)^2 = (s y - b / (2 s))^2 with s = sqrt(2 m) and m > 0 a root of the
  // resolvent cubic m^3 + a m^2 + (a^2 / 4 - c) m - b^2 / 8 = 0 (negative at 0, so one is positive).
  const double m = largestCubicRoot(a, a * a / 4.0 - c, -b * b / 8.0);
  if (!(m > 0.0)) return 0;
  const double s = std::sqrt(2.0 * m);
  appendQuadraticRoots(-s, a / 2.0 + m + b / (2.0 * s), roots, &count);
  appendQuadraticRoots(s, a / 2.0 + m - b / (2.0 * s), roots, &count);
  return count;
}

double doubleIntegratorObvpCost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& v1, double time_weight, double duration) {
  return costAt(coefficients(p0, v0, p1, v1), time_weight, duration);
}

ObvpSolution solveDoubleIntegratorObvp(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                       const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double time_weight,
                                       double min_duration) {
  const ObvpCoefficients k = coefficients(p0, v0, p1, v1);
  // Stationary points of J: time_weight T^4 - c1 T^2 - 2 c2 T - 3 c3 = 0.
  double roots[4];
  const int count = solveDepressedQuartic(-k.c1 / time_weight, -2.0 * k.c2 / time_weight, -3.0 * k.c3 / time_weight,
                                          roots);
  // J grows without bound at 0+ (unless the boundary states coincide) and at infinity, so its
  // minimum over [min_duration, inf) is at a stationary point or at min_duration.
  const double lower = std::max(min_duration, 1e-6);
  ObvpSolution best{costAt(k, time_weight, lower), lower};
  for (int i = 0; i < count; ++i) {
    if (!(roots[i] > lower)) continue;
    const double cost = costAt(k, time_weight, roots[i]);
    if (cost < best.cost) best = {cost, roots[i]};
  }
  return best;
}

CubicSegment doubleIntegratorObvpTrajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                            const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double duration) {
  const double t = duration;
  const Eigen::Vector3d position_gap = p1 - p0 - v0 * t;  // from coasting at v0
  const Eigen::Vector3d velocity_gap = v1 - v0;
  const Eigen::Vector3d jerk = (6.0 * velocity_gap * t - 12.0 * position_gap) / (t * t * t);
  const Eigen::Vector3d a0 = velocity_gap / t - jerk * t / 2.0;
  return {p0, v0, a0, jerk, duration};
}

}  // namespace active_hpe::planning
