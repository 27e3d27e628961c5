#pragma once
// The optimal boundary value problem of a double integrator (Fast-Planner's heuristic and "shot"):
// from (p0, v0) to (p1, v1), minimise  J = integral of |a(t)|^2 dt + time_weight * T.
// For a fixed T the optimum has linear acceleration and costs
//   f(T) = 12 |D|^2 / T^3 - 12 D.(v0 + v1) / T^2 + 4 (|v0|^2 + v0.v1 + |v1|^2) / T,  D = p1 - p0,
// and the best T is a root of the quartic time_weight T^4 - c1 T^2 - 2 c2 T - 3 c3 = 0 (closed form,
// Ferrari). Without acceleration limits or obstacles this lower-bounds every trajectory of the
// search, whose cost is the same integral, so it is an admissible A* heuristic; min_duration (the
// straight-line distance over the speed limit) tightens it without losing admissibility.

#include <Eigen/Core>

namespace active_hpe::planning {

struct ObvpSolution {
  double cost;      // J at the optimal duration
  double duration;  // T >= min_duration
};

ObvpSolution solveDoubleIntegratorObvp(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                       const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double time_weight,
                                       double min_duration);

// The cost f(T) + time_weight * T of a given duration T > 0 (for tests and cross-checks).
double doubleIntegratorObvpCost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& v1, double time_weight, double duration);

// The optimal trajectory of duration T: p(t) = p0 + v0 t + a0 t^2 / 2 + jerk t^3 / 6.
struct CubicSegment {
  Eigen::Vector3d p0, v0, a0, jerk;
  double duration;
  Eigen::Vector3d position(double t) const { return p0 + t * (v0 + t * (a0 / 2 + t * jerk / 6)); }
  Eigen::Vector3d velocity(double t) const { return v0 + t * (a0 + t * jerk / 2); }
  Eigen::Vector3d acceleration(double t) const { return a0 + t * jerk; }
};

CubicSegment doubleIntegratorObvpTrajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                            const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double duration);

// Real roots of y^4 + a y^2 + b y + c = 0 (depressed quartic); returns how many were written.
int solveDepressedQuartic(double a, double b, double c, double roots[4]);

}  // namespace active_hpe::planning
