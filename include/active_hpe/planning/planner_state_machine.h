#pragma once
// The planner's finite-state machine (Auto-Filmer's FSM), without ROS:
//   INIT -> WAIT_TARGET -> TRACK <-> HOVER, and EMERGENCY_STOP from anywhere once odometry goes stale.
// INIT waits for odometry and a map; WAIT_TARGET for the subject; TRACK replans at the planning
// rate; HOVER holds (the subject was lost, or no feasible trajectory was found several times in a
// row) and keeps trying; EMERGENCY_STOP stops at once and waits for odometry to come back.

#include <optional>
#include <string>

namespace active_hpe::planning {

enum class PlannerState { kInit, kWaitTarget, kTrack, kHover, kEmergencyStop };
const char* toString(PlannerState state);

struct PlannerStateMachineConfig {
  double odometry_timeout = 0.5;  // s: older odometry stops the vehicle
  double subject_timeout = 1.0;   // s: an older subject state counts as lost
  int max_plan_failures = 5;      // consecutive failed replans before hovering
  void validate() const;          // throws std::invalid_argument naming the bad field
};

// What the machine looks at: ages in seconds, empty for "never received".
struct PlannerInputs {
  std::optional<double> odometry_age;
  std::optional<double> subject_age;
  bool have_map = false;
};

class PlannerStateMachine {
 public:
  explicit PlannerStateMachine(const PlannerStateMachineConfig& config = {});

  // Re-evaluates the state; returns true when it changed (see reason()).
  bool update(const PlannerInputs& inputs);
  // The outcome of a replan attempted in TRACK or HOVER.
  void onPlanResult(bool success);

  PlannerState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  // Whether the planner should plan in this state.
  bool shouldPlan() const { return state_ == PlannerState::kTrack || state_ == PlannerState::kHover; }

 private:
  void enter(PlannerState state, const std::string& reason);

  PlannerStateMachineConfig config_;
  PlannerState state_ = PlannerState::kInit;
  std::string reason_ = "waiting for odometry and a map";
  int failures_ = 0;
  bool subject_fresh_ = false;
};

}  // namespace active_hpe::planning
