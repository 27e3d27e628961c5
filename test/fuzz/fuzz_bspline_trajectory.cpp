// libFuzzer target: the B-spline inputs, from bytes, one of
//   - a Bspline message as the trajectory server receives it (order, knots, control points, yaw and
//     pitch, ids) -> trajectoryFromMsg -> TrajectoryServer, commanded at times that may run backwards;
//   - a spline as the optimizer gets it (control points, knot span, some of them NaN, denormal or
//     infinite) -> evaluation at any time (NaN too), derivatives, time re-allocation, a least-squares
//     fit, and BsplineOptimizer against cylinders, with a J_pose term that may be NaN.
// Refusals are std::invalid_argument or a reported failure; anything else (a crash, an ASan/UBSan
// report, another exception, a non-finite command from an accepted message) is a finding.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "active_hpe/control/trajectory_server.h"
#include "active_hpe/planning/bspline_msg.h"
#include "active_hpe/planning/bspline_optimizer.h"
#include "active_hpe/planning/uniform_bspline.h"
#include "analytic_fields.h"

using namespace active_hpe;
using namespace active_hpe::planning;

namespace {

double anyDouble(FuzzedDataProvider& in, double range) {
  switch (in.ConsumeIntegralInRange(0, 15)) {
    case 0: return std::nan("");
    case 1: return in.ConsumeBool() ? HUGE_VAL : -HUGE_VAL;
    case 2: return in.ConsumeFloatingPoint<double>();
    default: return in.ConsumeFloatingPointInRange(-range, range);
  }
}

void commandFromMessage(FuzzedDataProvider& in) {
  active_hpe::Bspline msg;
  msg.trajectory_id = in.ConsumeIntegralInRange<int64_t>(-2, 5);
  msg.start_time = ros::Time(in.ConsumeIntegralInRange(0, 100), 0);
  msg.order = in.ConsumeIntegralInRange(-1, 17);
  const int points = in.ConsumeIntegralInRange(0, 24);
  const double span = in.ConsumeBool() ? in.ConsumeFloatingPointInRange(1e-3, 2.0) : anyDouble(in, 5.0);
  const double knot0 = in.ConsumeFloatingPointInRange(-5.0, 5.0);
  const int knots = points + msg.order + 1 + (in.ConsumeIntegralInRange(0, 9) == 0 ? in.ConsumeIntegralInRange(-2, 2) : 0);
  for (int i = 0; i < std::max(0, knots); ++i)
    msg.knots.push_back(in.ConsumeIntegralInRange(0, 31) == 0 ? anyDouble(in, 10.0) : knot0 + i * span);
  for (int i = 0; i < points; ++i) {
    geometry_msgs::Point p;
    p.x = anyDouble(in, 50.0);
    p.y = anyDouble(in, 50.0);
    p.z = anyDouble(in, 50.0);
    msg.pos_pts.push_back(p);
  }
  msg.yaw_dt = in.ConsumeBool() ? span : anyDouble(in, 2.0);
  for (int i = in.ConsumeIntegralInRange(0, 12); i > 0; --i) msg.yaw_pts.push_back(anyDouble(in, 10.0));
  for (int i = in.ConsumeIntegralInRange(0, 12); i > 0; --i) msg.pitch_pts.push_back(anyDouble(in, 2.0));

  std::string reason;
  const std::optional<Trajectory> trajectory = trajectoryFromMsg(msg, &reason);
  if (!trajectory) return;  // refused with a reason
  control::TrajectoryServer server;
  server.setTrajectory(*trajectory, &reason);
  double time = trajectory->start_time;
  while (in.remaining_bytes() > 0) {
    time += in.ConsumeFloatingPointInRange(-3.0, 3.0);  // also backwards: a restarted clock
    if (in.ConsumeBool()) server.onHeartbeat(time);
    const std::optional<control::Command> command = server.commandAt(time);
    // An accepted message gives finite commands, whatever the time.
    if (command && !(command->position.allFinite() && command->velocity.allFinite() &&
                     command->acceleration.allFinite() && std::isfinite(command->yaw) && std::isfinite(command->yaw_dot)))
      std::abort();
  }
}

void optimizeSpline(FuzzedDataProvider& in) {
  const int degree = in.ConsumeIntegralInRange(1, 5);
  const int points = in.ConsumeIntegralInRange(degree + 1, 16);
  Eigen::MatrixXd control(3, points);
  for (int i = 0; i < points; ++i)
    for (int a = 0; a < 3; ++a) control(a, i) = in.ConsumeIntegralInRange(0, 63) == 0 ? anyDouble(in, 20.0)
                                                                                     : in.ConsumeFloatingPointInRange(-20.0, 20.0);
  // Mostly a knot span of the planner's order; else denormal, NaN, infinite or any double (the
  // constructor refuses a denormal span and one whose duration overflows).
  double span = 0.0;
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: span = in.ConsumeFloatingPointInRange(0.05, 2.0); break;
    case 1: span = in.ConsumeFloatingPointInRange(1e-3, 1e3); break;
    case 2: span = std::numeric_limits<double>::denorm_min() * in.ConsumeIntegralInRange(1, 1 << 30); break;
    default: span = anyDouble(in, 1e3); break;
  }
  std::optional<UniformBspline> spline;
  try {
    spline.emplace(control, degree, span);
  } catch (const std::invalid_argument&) {
    return;
  }
  // By the convex hull property a position is finite when the control points are (short of overflow).
  const bool moderate_points = control.allFinite() && control.cwiseAbs().maxCoeff() <= 1e300;
  for (int k = 0; k < 4; ++k) {
    // Times mostly inside the domain, else NaN (refused) or anything (clamped).
    const double t = in.ConsumeBool() ? in.ConsumeFloatingPointInRange(-1.0, spline->duration() + 1.0)
                                      : anyDouble(in, spline->duration() + 1.0);
    try {
      const Eigen::VectorXd position = spline->evaluate(t);
      (void)spline->evaluateDerivative(t, in.ConsumeIntegralInRange(0, degree + 1));
      if (moderate_points && !position.allFinite()) std::abort();
    } catch (const std::invalid_argument&) {
      if (!std::isnan(t)) std::abort();  // only a NaN time is refused
    }
  }
  const double max_velocity = in.ConsumeFloatingPointInRange(0.1, 5.0), max_acceleration = in.ConsumeFloatingPointInRange(0.1, 5.0);
  try {
    (void)spline->reallocatedForLimits(max_velocity, max_acceleration);
  } catch (const std::invalid_argument&) {
  }
  if (degree >= 3) {
    try {
      const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
      (void)UniformBspline::fit(control, span, zero, zero, zero, zero, degree);
    } catch (const std::invalid_argument&) {
    }
  }

  // Finite control points within 10 km only, or non-finite ones: the dense clearance check of a
  // finite curve millions of km long would sample it for ever.
  const bool finite_points = control.allFinite();
  if (finite_points && control.cwiseAbs().maxCoeff() > 1e4) return;
  BsplineOptimizerConfig config;
  config.max_iterations = in.ConsumeIntegralInRange(1, 40);
  config.max_rebounds = in.ConsumeIntegralInRange(0, 2);
  config.feasibility_weight = in.ConsumeFloatingPointInRange(0.0, 2.0);
  const BsplineOptimizer optimizer(config);
  const test::CylinderField field({{Eigen::Vector2d(in.ConsumeFloatingPointInRange(-10.0, 10.0), in.ConsumeFloatingPointInRange(-10.0, 10.0)),
                                    in.ConsumeFloatingPointInRange(0.1, 2.0)}});
  // Sometimes a J_pose term, a NaN one (its centre NaN) now and then.
  std::optional<test::BowlField> pose_field;
  bool nan_field = false;
  if (in.ConsumeBool()) {
    nan_field = in.ConsumeIntegralInRange(0, 3) == 0;
    pose_field.emplace(nan_field ? Eigen::Vector3d::Constant(std::nan("")) : Eigen::Vector3d(in.ConsumeFloatingPointInRange(-10.0, 10.0), 0.0, 1.5));
  }
  CostTerms terms;
  terms.field = pose_field ? &*pose_field : nullptr;
  const OptimizationResult result = optimizer.optimize(*spline, field, terms);
  if (result.ok() && !(result.trajectory && result.trajectory->controlPoints().allFinite())) std::abort();
  // A non-finite cost at the start is reported as such, with no trajectory.
  const bool has_free_points = spline->dimension() == 3 && spline->numControlPoints() > 2 * degree;
  if (has_free_points && (!finite_points || nan_field) &&
      !(result.status == OptimizationStatus::kNonFiniteCost && !result.trajectory))
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  if (in.ConsumeBool())
    commandFromMessage(in);
  else
    optimizeSpline(in);
  return 0;
}
