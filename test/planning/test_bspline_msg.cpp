#include <gtest/gtest.h>

#include <limits>

#include "active_hpe/planning/bspline_msg.h"

using active_hpe::planning::Trajectory;
using active_hpe::planning::trajectoryFromMsg;
using active_hpe::planning::trajectoryToMsg;
using active_hpe::planning::UniformBspline;

namespace {

Trajectory sampleTrajectory() {
  Eigen::MatrixXd control(3, 6);
  control << 0, 1, 2, 4, 5, 7,  //
      0, 0, 1, 1, 2, 2,         //
      1, 1, 1, 2, 2, 2;
  Eigen::MatrixXd yaw(1, 6);
  yaw << 0, 0.1, 0.2, 0.3, 0.4, 0.5;
  return Trajectory{42, 12.5, UniformBspline(control, 3, 0.4), UniformBspline(yaw, 3, 0.4), std::nullopt};
}

}  // namespace

TEST(BsplineMsg, RoundTripKeepsTheCurve) {
  const Trajectory original = sampleTrajectory();
  const active_hpe::Bspline msg = trajectoryToMsg(original, "world");
  EXPECT_EQ(msg.knots.size(), 6u + 3u + 1u);
  std::string reason;
  const std::optional<Trajectory> back = trajectoryFromMsg(msg, &reason);
  ASSERT_TRUE(back) << reason;
  EXPECT_EQ(back->id, 42);
  EXPECT_NEAR(back->start_time, 12.5, 1e-9);
  ASSERT_TRUE(back->yaw);
  EXPECT_FALSE(back->pitch);
  for (double t = 0.0; t <= original.position.duration(); t += 0.05) {
    EXPECT_NEAR((back->position.evaluate(t) - original.position.evaluate(t)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(back->yaw->evaluate(t)[0], original.yaw->evaluate(t)[0], 1e-12);
  }
}

TEST(BsplineMsg, KnotsNotStartingAtTheOrderShiftTheStartTime) {
  active_hpe::Bspline msg = trajectoryToMsg(sampleTrajectory(), "world");
  for (double& knot : msg.knots) knot += 1.0;  // knots[order] = 1 s after start_time
  std::string reason;
  const std::optional<Trajectory> back = trajectoryFromMsg(msg, &reason);
  ASSERT_TRUE(back) << reason;
  EXPECT_NEAR(back->start_time, 13.5, 1e-9);
}

TEST(BsplineMsg, RejectsMalformedMessages) {
  const active_hpe::Bspline good = trajectoryToMsg(sampleTrajectory(), "world");
  std::string reason;

  active_hpe::Bspline msg = good;
  msg.knots.pop_back();
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));

  msg = good;
  msg.knots[4] += 0.1;
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));
  EXPECT_NE(reason.find("uniform"), std::string::npos);

  msg = good;
  msg.pos_pts[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));

  msg = good;
  msg.pos_pts.resize(3);
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));

  msg = good;
  msg.yaw_pts.resize(2);
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));

  msg = good;
  msg.order = 0;
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));
}

// Found by fuzzing (test/fuzz/fuzz_bspline_trajectory): messages whose splines overflow when evaluated.
TEST(BsplineMsg, RejectsSplinesThatOverflow) {
  const active_hpe::Bspline good = trajectoryToMsg(sampleTrajectory(), "world");
  std::string reason;
  ASSERT_TRUE(trajectoryFromMsg(good, &reason));

  active_hpe::Bspline msg = good;  // a denormal knot span: t / span is infinite
  for (size_t i = 0; i < msg.knots.size(); ++i) msg.knots[i] = 1e-310 * static_cast<double>(i);
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));

  msg = good;  // a yaw of 1e307 rad: its rate is NaN
  msg.yaw_pts[0] = -1e307;
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));
  EXPECT_NE(reason.find("yaw_pts"), std::string::npos);

  msg = good;  // a yaw knot span whose duration overflows: the spline constructor had thrown
  msg.yaw_dt = std::numeric_limits<double>::max() / 2.0;
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));
  EXPECT_NE(reason.find("finite duration"), std::string::npos);

  msg = good;
  msg.pos_pts[1].x = 1e300;
  EXPECT_FALSE(trajectoryFromMsg(msg, &reason));
  EXPECT_NE(reason.find("within 1e6 m"), std::string::npos);
}
