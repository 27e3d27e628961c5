#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "active_hpe/sim/gimbal.h"
#include "active_hpe/sim/sim_clock.h"

namespace sim = active_hpe::sim;

TEST(Gimbal, PitchAndYawTowardATarget) {
  EXPECT_NEAR(sim::pitchToward({0, 0, 2}, {2, 0, 0}), M_PI / 4, 1e-12);   // 45 deg down
  EXPECT_NEAR(sim::pitchToward({0, 0, 0}, {0, 3, 3}), -M_PI / 4, 1e-12);  // 45 deg up
  EXPECT_NEAR(sim::pitchToward({1, 1, 1}, {5, 4, 1}), 0.0, 1e-12);
  EXPECT_NEAR(sim::yawToward({1, 1, 1}, {1, 4, 0}), M_PI / 2, 1e-12);
  EXPECT_NEAR(sim::yawToward({1, 1, 1}, {-2, 1, 3}), M_PI, 1e-12);
}

TEST(Gimbal, RateLimitsAndRange) {
  sim::GimbalConfig config;
  config.max_rate = 1.0;
  config.max_pan_rate = 2.0;
  sim::Gimbal gimbal(config, 0.0, 3.0);
  gimbal.step(0.8, -3.0, 0.1);
  EXPECT_NEAR(gimbal.pitch(), 0.1, 1e-12);
  EXPECT_NEAR(std::remainder(gimbal.pan() - 3.2, 2.0 * M_PI), 0.0, 1e-12);  // the short way round, through pi
  for (int i = 0; i < 100; ++i) gimbal.step(0.8, -3.0, 0.1);
  EXPECT_NEAR(gimbal.pitch(), 0.8, 1e-12);  // arrives, no overshoot
  EXPECT_NEAR(gimbal.pan(), -3.0, 1e-12);
  for (int i = 0; i < 100; ++i) gimbal.step(3.0, std::nan(""), 0.1);
  EXPECT_NEAR(gimbal.pitch(), config.max_pitch, 1e-12);
  EXPECT_NEAR(gimbal.pan(), -3.0, 1e-12);  // a NaN target holds the axis
  gimbal.step(std::nan(""), 1.0, 0.1);
  EXPECT_NEAR(gimbal.pitch(), config.max_pitch, 1e-12);
  config.min_pitch = 1.0;
  config.max_pitch = 0.5;
  EXPECT_THROW(sim::Gimbal{config}, std::invalid_argument);
  config = sim::GimbalConfig{};
  config.max_pan_rate = 0.0;
  EXPECT_THROW(sim::Gimbal{config}, std::invalid_argument);
}

TEST(Gimbal, OpticalAxisKeepsItsYawAndPitchWhateverTheBodyAttitude) {
  sim::Gimbal gimbal;
  for (int i = 0; i < 100; ++i) gimbal.step(0.3, 1.2, 0.1);
  ASSERT_NEAR(gimbal.pitch(), 0.3, 1e-12);
  ASSERT_NEAR(gimbal.pan(), 1.2, 1e-12);
  for (const Eigen::Vector3d& attitude : {Eigen::Vector3d(1.2, -0.3, 0.0), Eigen::Vector3d(1.2, 0.0, 0.0),
                                          Eigen::Vector3d(-2.0, 0.25, 0.2), Eigen::Vector3d(0.4, 0.1, -0.3)}) {
    // yaw, pitch, roll of the body: the camera must not follow any of them.
    const Eigen::Quaterniond body(Eigen::AngleAxisd(attitude[0], Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(attitude[1], Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(attitude[2], Eigen::Vector3d::UnitX()));
    const Eigen::Isometry3d camera = gimbal.cameraInBody(body);
    EXPECT_NEAR((camera.translation() - Eigen::Vector3d(0.1, 0.0, -0.05)).norm(), 0.0, 1e-12);
    const Eigen::Matrix3d world_camera = body.toRotationMatrix() * camera.linear();
    const Eigen::Vector3d optical_axis = world_camera.col(2);  // z forward
    EXPECT_NEAR(std::asin(-optical_axis.z()), 0.3, 1e-9) << attitude.transpose();
    EXPECT_NEAR(std::atan2(optical_axis.y(), optical_axis.x()), 1.2, 1e-9);  // the pan, not the body's yaw
    EXPECT_NEAR(world_camera.col(0).z(), 0.0, 1e-9);                         // x right stays level
    EXPECT_LT(world_camera.col(1).z(), 0.0);                                 // y points down
  }
}

TEST(SimClock, RealTimeFactorPacesTheSteps) {
  sim::SimClockConfig config;
  config.real_time_factor = 2.0;
  sim::SimClock clock(config, 100.0);
  EXPECT_EQ(clock.stepsDue(100.0), 0);
  const int due = clock.stepsDue(100.05);  // 0.05 wall s x 2 = 0.1 sim s = 50 steps
  EXPECT_EQ(due, 50);
  clock.advance(due);
  EXPECT_EQ(clock.stepsDue(100.05), 0);
  EXPECT_NEAR(clock.time(), 0.1, 1e-12);
}

TEST(SimClock, FallingBehindBuildsNoBacklog) {
  sim::SimClockConfig config;
  config.max_steps_per_tick = 10;
  sim::SimClock clock(config, 0.0);
  const int due = clock.stepsDue(1.0);  // 500 steps late
  EXPECT_EQ(due, 10);
  clock.advance(due);
  EXPECT_EQ(clock.stepsDue(1.0), 0);    // the rest was forgotten
  EXPECT_EQ(clock.stepsDue(1.004), 2);  // and pacing resumes from here
}

TEST(SimClock, AsFastAsPossible) {
  sim::SimClockConfig config;
  config.real_time_factor = 0.0;
  config.max_steps_per_tick = 37;
  sim::SimClock clock(config, 0.0);
  EXPECT_EQ(clock.stepsDue(0.0), 37);
}

// A lockstep clock with the given acknowledgers, every one of them ready: released from time 0.
sim::SimClock startedLockstepClock(sim::SimClockConfig config, std::vector<std::string> acknowledgers) {
  config.lockstep = true;
  config.acknowledgers = acknowledgers;
  sim::SimClock clock(config, 0.0);
  for (const std::string& name : acknowledgers) clock.acknowledge(name, 0.0);
  return clock;
}

TEST(SimClock, LockstepHoldsTimeZeroUntilEveryAcknowledgerIsReady) {
  sim::SimClockConfig config;
  config.real_time_factor = 0.0;
  config.lockstep = true;
  config.acknowledgers = {"/camera", "/planner"};
  config.startup_timeout = 10.0;
  sim::SimClock clock(config, 0.0);
  EXPECT_EQ(clock.stepsDue(0.0), 0);
  EXPECT_FALSE(clock.acknowledge("/someone_else", 0.0));
  EXPECT_TRUE(clock.acknowledge("/camera", 0.0));
  EXPECT_EQ(clock.stepsDue(1.0), 0);
  EXPECT_EQ(clock.unacknowledged(), std::vector<std::string>{"/planner"});
  EXPECT_FALSE(clock.started());
  clock.acknowledge("/planner", 0.0);
  EXPECT_GT(clock.stepsDue(2.0), 0);
  EXPECT_TRUE(clock.started());

  sim::SimClock silent(config, 0.0);  // nobody answers: it starts after the startup timeout
  EXPECT_EQ(silent.stepsDue(9.9), 0);
  EXPECT_GT(silent.stepsDue(10.0), 0);
  EXPECT_EQ(silent.startedWithout(), (std::vector<std::string>{"/camera", "/planner"}));
  EXPECT_TRUE(clock.startedWithout().empty());
}

TEST(SimClock, LockstepHoldsAtEachFrameUntilEveryAcknowledgerHasIt) {
  sim::SimClockConfig config;
  config.real_time_factor = 0.0;
  config.frame_period = 0.1;  // 50 steps
  config.ack_timeout = 2.0;
  sim::SimClock clock = startedLockstepClock(config, {"/hpe", "/mapping"});
  EXPECT_EQ(clock.stepsDue(0.0), 50);  // up to the first frame, not past it
  clock.advance(50);
  EXPECT_TRUE(clock.atFrameBoundary());
  EXPECT_EQ(clock.stepsDue(0.5), 0);
  EXPECT_TRUE(clock.waitingForAcknowledgement());
  clock.acknowledge("/hpe", 0.05);  // an older frame does not release it
  clock.acknowledge("/mapping", 0.1);
  EXPECT_EQ(clock.stepsDue(1.0), 0);
  EXPECT_EQ(clock.unacknowledged(), std::vector<std::string>{"/hpe"});
  clock.acknowledge("/hpe", 0.1);
  EXPECT_EQ(clock.stepsDue(1.1), 50);
  EXPECT_FALSE(clock.waitingForAcknowledgement());
  clock.advance(50);
  clock.acknowledge("/hpe", 0.2);      // one of the two
  EXPECT_EQ(clock.stepsDue(2.0), 0);   // held at 0.2 s: the wait starts at wall 2.0
  EXPECT_EQ(clock.stepsDue(3.9), 0);
  EXPECT_EQ(clock.stepsDue(4.0), 50);  // timed out after 2 wall s
  EXPECT_EQ(clock.timeouts(), 1);
}

TEST(SimClock, LockstepHoldsAtTheFirstStepAtOrAfterEachFrameTime) {
  sim::SimClockConfig config;  // 15 Hz frames, 2 ms steps: frames fall between steps
  config.real_time_factor = 0.0;
  sim::SimClock clock = startedLockstepClock(config, {"/hpe"});
  double wall = 0.0;
  for (int frame = 1; frame <= 30; ++frame) {
    while (!clock.atFrameBoundary()) clock.advance(clock.stepsDue(wall));
    const double frame_time = frame / 15.0;
    EXPECT_GE(clock.time(), frame_time - 1e-9) << frame;
    EXPECT_LT(clock.time(), frame_time + config.step) << frame;
    EXPECT_EQ(clock.stepsDue(wall), 0);
    clock.acknowledge("/hpe", frame_time);  // stamped with the frame's own time
    wall += 0.01;
    ASSERT_GT(clock.stepsDue(wall), 0) << frame;
  }
  EXPECT_EQ(clock.timeouts(), 0);
}

TEST(SimClock, LockstepCatchesUpOnAFramesWaitButNeverRunsAheadOfTheRealTimeFactor) {
  sim::SimClockConfig config;
  config.real_time_factor = 1.0;
  config.step = 0.002;
  config.frame_period = 0.1;  // 50 steps
  config.max_steps_per_tick = 1000;
  sim::SimClock clock = startedLockstepClock(config, {"/hpe"});
  // Paced while the loop keeps up: 0.05 wall s after the start, 25 steps.
  EXPECT_EQ(clock.stepsDue(0.0), 0);
  EXPECT_EQ(clock.stepsDue(0.05), 25);
  clock.advance(25);
  EXPECT_EQ(clock.stepsDue(0.1), 25);  // up to the frame at 0.1 s
  clock.advance(25);
  // The frame takes the loop 0.25 wall s: once it is acknowledged, the next frame is due at once
  // (sim time is behind the wall clock), not a paced frame period later.
  EXPECT_EQ(clock.stepsDue(0.2), 0);
  clock.acknowledge("/hpe", 0.1);
  EXPECT_EQ(clock.stepsDue(0.35), 50);
  clock.advance(50);
  clock.acknowledge("/hpe", 0.2);
  EXPECT_EQ(clock.stepsDue(0.36), 50);  // still behind: on to the frame at 0.3 s
  clock.advance(50);
  // Fast acknowledgements: caught up, it is paced again, never ahead of the wall clock.
  clock.acknowledge("/hpe", 0.3);
  EXPECT_EQ(clock.stepsDue(0.37), 35);  // to 0.37 sim s, not to the frame at 0.4 s
  clock.advance(35);
  EXPECT_EQ(clock.stepsDue(0.37), 0);
  EXPECT_EQ(clock.stepsDue(0.38), 5);
  EXPECT_EQ(clock.timeouts(), 0);
}

TEST(SimClock, LockstepHoldsAtEveryCommandTimeUntilItsCommandArrives) {
  sim::SimClockConfig config;
  config.real_time_factor = 0.0;
  config.step = 0.01;
  config.frame_period = 0.1;     // 10 steps
  config.command_period = 0.04;  // 4 steps: holds at 4, 8, 10 (frame), 12, 16, 20 (both), ...
  config.ack_timeout = 1.0;
  sim::SimClock clock = startedLockstepClock(config, {"/hpe"});
  EXPECT_EQ(clock.stepsDue(0.0), 4);
  clock.advance(4);
  EXPECT_EQ(clock.stepsDue(0.0), 0);
  clock.acknowledgeCommand(0.03);  // an older command does not release it
  EXPECT_EQ(clock.stepsDue(0.0), 0);
  clock.acknowledgeCommand(0.04);
  EXPECT_EQ(clock.stepsDue(0.0), 4);
  clock.advance(4);
  clock.acknowledgeCommand(0.08);
  EXPECT_EQ(clock.stepsDue(0.0), 2);  // on to the frame at step 10
  clock.advance(2);
  EXPECT_EQ(clock.stepsDue(0.0), 0);
  clock.acknowledge("/hpe", 0.1);
  EXPECT_EQ(clock.stepsDue(0.0), 2);
  clock.advance(2);
  clock.acknowledgeCommand(0.12);
  clock.advance(clock.stepsDue(0.0));
  clock.acknowledgeCommand(0.16);
  EXPECT_EQ(clock.stepsDue(0.0), 4);
  clock.advance(4);                    // step 20: a frame and a command time at once
  clock.acknowledgeCommand(0.2);
  EXPECT_EQ(clock.stepsDue(0.0), 0);   // the frame is still to come
  clock.acknowledge("/hpe", 0.2);
  EXPECT_EQ(clock.stepsDue(0.0), 4);
  clock.advance(4);
  EXPECT_EQ(clock.stepsDue(0.5), 0);
  EXPECT_EQ(clock.stepsDue(1.5), 4);   // no command within the timeout: it goes on, counted
  EXPECT_EQ(clock.commandTimeouts(), 1);
  EXPECT_EQ(clock.timeouts(), 0);
}

TEST(SimClock, ValidateNamesTheBadField) {
  sim::SimClockConfig config;
  config.step = 0.0;
  try {
    config.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos);
  }
}

TEST(SimClock, ValidateRefusesACommandPeriodBetweenSteps) {
  sim::SimClockConfig config;
  config.step = 0.002;
  config.command_period = 0.005;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.command_period = 0.01;
  EXPECT_NO_THROW(config.validate());
  config.lockstep = true;
  config.acknowledgers.clear();
  EXPECT_THROW(config.validate(), std::invalid_argument);
}
