#include <gtest/gtest.h>

#include "active_hpe/planning/planner_state_machine.h"

using namespace active_hpe::planning;

namespace {
PlannerInputs fresh() { return PlannerInputs{0.05, 0.1, true}; }
}  // namespace

TEST(PlannerStateMachine, StartsUpThroughInitAndWaitTarget) {
  PlannerStateMachine fsm;
  EXPECT_EQ(fsm.state(), PlannerState::kInit);
  EXPECT_FALSE(fsm.update(PlannerInputs{std::nullopt, std::nullopt, false}));
  EXPECT_FALSE(fsm.update(PlannerInputs{0.01, std::nullopt, false}));  // no map yet
  EXPECT_TRUE(fsm.update(PlannerInputs{0.01, std::nullopt, true}));
  EXPECT_EQ(fsm.state(), PlannerState::kWaitTarget);
  EXPECT_FALSE(fsm.shouldPlan());
  EXPECT_TRUE(fsm.update(fresh()));
  EXPECT_EQ(fsm.state(), PlannerState::kTrack);
  EXPECT_TRUE(fsm.shouldPlan());
}

TEST(PlannerStateMachine, HoversAfterRepeatedFailuresAndResumes) {
  PlannerStateMachineConfig config;
  config.max_plan_failures = 3;
  PlannerStateMachine fsm(config);
  fsm.update(fresh());
  fsm.update(fresh());
  ASSERT_EQ(fsm.state(), PlannerState::kTrack);
  fsm.onPlanResult(false);
  fsm.onPlanResult(false);
  fsm.onPlanResult(true);  // a success resets the count
  fsm.onPlanResult(false);
  fsm.onPlanResult(false);
  EXPECT_EQ(fsm.state(), PlannerState::kTrack);
  fsm.onPlanResult(false);
  EXPECT_EQ(fsm.state(), PlannerState::kHover);
  EXPECT_NE(fsm.reason().find("no feasible trajectory"), std::string::npos);
  EXPECT_TRUE(fsm.shouldPlan());
  fsm.onPlanResult(true);
  EXPECT_EQ(fsm.state(), PlannerState::kTrack);
}

TEST(PlannerStateMachine, LosingTheSubjectHoversUntilItIsBack) {
  PlannerStateMachine fsm;
  fsm.update(fresh());
  fsm.update(fresh());
  EXPECT_TRUE(fsm.update(PlannerInputs{0.05, 2.0, true}));
  EXPECT_EQ(fsm.state(), PlannerState::kHover);
  EXPECT_EQ(fsm.reason(), "the subject was lost");
  fsm.onPlanResult(true);  // planned a hover turn while the subject is stale: stay
  EXPECT_EQ(fsm.state(), PlannerState::kHover);
  fsm.update(fresh());
  fsm.onPlanResult(true);
  EXPECT_EQ(fsm.state(), PlannerState::kTrack);
}

TEST(PlannerStateMachine, StaleOdometryStopsFromAnyFlyingState) {
  PlannerStateMachine fsm;
  fsm.update(fresh());
  fsm.update(fresh());
  EXPECT_TRUE(fsm.update(PlannerInputs{0.8, 0.1, true}));
  EXPECT_EQ(fsm.state(), PlannerState::kEmergencyStop);
  EXPECT_FALSE(fsm.shouldPlan());
  EXPECT_FALSE(fsm.update(PlannerInputs{1.5, 0.1, true}));
  EXPECT_TRUE(fsm.update(fresh()));
  EXPECT_EQ(fsm.state(), PlannerState::kHover);
}

TEST(PlannerStateMachineConfig, RejectsNonsense) {
  PlannerStateMachineConfig config;
  config.max_plan_failures = 0;
  EXPECT_THROW(PlannerStateMachine{config}, std::invalid_argument);
}
