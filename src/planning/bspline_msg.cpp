#include "active_hpe/planning/bspline_msg.h"

#include <cmath>

namespace active_hpe::planning {
namespace {

// Found by fuzzing: a shorter knot span makes t / span overflow when the spline is evaluated, and
// larger control points (m, rad) overflow its derivatives (NaN velocities and yaw rates).
constexpr double kMinKnotSpan = 1e-6;      // s
constexpr double kMaxControlPoint = 1e6;   // m or rad

bool allFinite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

bool allWithinBounds(const std::vector<double>& values) {
  for (double v : values)
    if (!(std::abs(v) <= kMaxControlPoint)) return false;
  return true;
}

// A 1-D spline of `degree` from control points with knot span dt; empty points give nothing.
bool scalarSpline(const std::vector<double>& points, int degree, double dt, const char* name,
                  std::optional<UniformBspline>* spline, std::string* reason) {
  if (points.empty()) return true;
  const int num_points = static_cast<int>(points.size());
  if (num_points <= degree || !(dt >= kMinKnotSpan) || !UniformBspline::isValidKnotSpan(dt, num_points - degree) ||
      !allWithinBounds(points)) {
    *reason = std::string(name) + ": need more than `order` control points within 1e6 rad and a yaw_dt >= 1e-6 s "
              "with a finite duration";
    return false;
  }
  Eigen::MatrixXd control = Eigen::Map<const Eigen::RowVectorXd>(points.data(), static_cast<Eigen::Index>(points.size()));
  spline->emplace(std::move(control), degree, dt);
  return true;
}

}  // namespace

std::optional<Trajectory> trajectoryFromMsg(const active_hpe::Bspline& msg, std::string* reason) {
  const int degree = msg.order;
  const int n_points = static_cast<int>(msg.pos_pts.size());
  if (degree < 1 || degree > UniformBspline::kMaxDegree || n_points <= degree) {
    *reason = "order " + std::to_string(degree) + " with " + std::to_string(n_points) + " control points";
    return std::nullopt;
  }
  if (static_cast<int>(msg.knots.size()) != n_points + degree + 1 || !allFinite(msg.knots)) {
    *reason = "expected " + std::to_string(n_points + degree + 1) + " finite knots, got " + std::to_string(msg.knots.size());
    return std::nullopt;
  }
  const double span = msg.knots[1] - msg.knots[0];
  for (size_t i = 1; i < msg.knots.size(); ++i) {
    if (!(span >= kMinKnotSpan) || std::abs(msg.knots[i] - msg.knots[i - 1] - span) > 1e-6 * std::max(1.0, span)) {
      *reason = "the knot vector is not uniform and increasing by at least 1e-6 s";
      return std::nullopt;
    }
  }
  Eigen::MatrixXd control(3, n_points);
  for (int i = 0; i < n_points; ++i) {
    control.col(i) << msg.pos_pts[i].x, msg.pos_pts[i].y, msg.pos_pts[i].z;
  }
  if (!(control.allFinite() && control.cwiseAbs().maxCoeff() <= kMaxControlPoint)) {
    *reason = "position control points must be finite and within 1e6 m";
    return std::nullopt;
  }
  std::optional<UniformBspline> yaw, pitch;
  if (!scalarSpline(msg.yaw_pts, degree, msg.yaw_dt, "yaw_pts", &yaw, reason) ||
      !scalarSpline(msg.pitch_pts, degree, msg.yaw_dt, "pitch_pts", &pitch, reason))
    return std::nullopt;
  // The spline's parameter 0 sits at knots[order]: shift start_time if the sender's knots do not start there.
  const double start_time = msg.start_time.toSec() + msg.knots[degree];
  return Trajectory{msg.trajectory_id, start_time, UniformBspline(std::move(control), degree, span),
                    std::move(yaw), std::move(pitch)};
}

active_hpe::Bspline trajectoryToMsg(const Trajectory& trajectory, const std::string& frame_id) {
  active_hpe::Bspline msg;
  msg.header.frame_id = frame_id;
  msg.trajectory_id = trajectory.id;
  msg.start_time = ros::Time(trajectory.start_time);
  msg.order = trajectory.position.degree();
  const Eigen::VectorXd knots = trajectory.position.knots();
  msg.knots.assign(knots.data(), knots.data() + knots.size());
  const Eigen::MatrixXd& control = trajectory.position.controlPoints();
  msg.pos_pts.resize(control.cols());
  for (int i = 0; i < control.cols(); ++i) {
    msg.pos_pts[i].x = control(0, i);
    msg.pos_pts[i].y = control(1, i);
    msg.pos_pts[i].z = control(2, i);
  }
  auto copy_scalar = [&](const std::optional<UniformBspline>& spline, std::vector<double>* out) {
    if (!spline) return;
    const Eigen::MatrixXd& points = spline->controlPoints();
    out->assign(points.data(), points.data() + points.size());
    msg.yaw_dt = spline->knotSpan();
  };
  copy_scalar(trajectory.yaw, &msg.yaw_pts);
  copy_scalar(trajectory.pitch, &msg.pitch_pts);
  return msg;
}

}  // namespace active_hpe::planning
