#include "active_hpe/planning/planner_state_machine.h"

#include <stdexcept>

namespace active_hpe::planning {

const char* toString(PlannerState state) {
  switch (state) {
    case PlannerState::kInit: return "INIT";
    case PlannerState::kWaitTarget: return "WAIT_TARGET";
    case PlannerState::kTrack: return "TRACK";
    case PlannerState::kHover: return "HOVER";
    case PlannerState::kEmergencyStop: return "EMERGENCY_STOP";
  }
  return "?";
}

void PlannerStateMachineConfig::validate() const {
  if (!(odometry_timeout > 0.0)) throw std::invalid_argument("PlannerStateMachineConfig.odometry_timeout must be > 0");
  if (!(subject_timeout > 0.0)) throw std::invalid_argument("PlannerStateMachineConfig.subject_timeout must be > 0");
  if (max_plan_failures < 1) throw std::invalid_argument("PlannerStateMachineConfig.max_plan_failures must be >= 1");
}

PlannerStateMachine::PlannerStateMachine(const PlannerStateMachineConfig& config) : config_(config) {
  config_.validate();
}

void PlannerStateMachine::enter(PlannerState state, const std::string& reason) {
  state_ = state;
  reason_ = reason;
  failures_ = 0;
}

bool PlannerStateMachine::update(const PlannerInputs& inputs) {
  const PlannerState before = state_;
  const bool odometry_fresh = inputs.odometry_age && *inputs.odometry_age <= config_.odometry_timeout;
  subject_fresh_ = inputs.subject_age && *inputs.subject_age <= config_.subject_timeout;
  if (!odometry_fresh) {
    if (state_ != PlannerState::kInit && state_ != PlannerState::kEmergencyStop)
      enter(PlannerState::kEmergencyStop, "odometry is stale");
    return state_ != before;
  }
  switch (state_) {
    case PlannerState::kInit:
      if (inputs.have_map) enter(PlannerState::kWaitTarget, "odometry and map received; waiting for the subject");
      break;
    case PlannerState::kWaitTarget:
      if (subject_fresh_) enter(PlannerState::kTrack, "subject received");
      break;
    case PlannerState::kTrack:
      if (!subject_fresh_) enter(PlannerState::kHover, "the subject was lost");
      break;
    case PlannerState::kHover:
      break;  // leaves on a successful plan
    case PlannerState::kEmergencyStop:
      enter(PlannerState::kHover, "odometry is back");
      break;
  }
  return state_ != before;
}

void PlannerStateMachine::onPlanResult(bool success) {
  if (success) {
    if (state_ == PlannerState::kHover && subject_fresh_) enter(PlannerState::kTrack, "a feasible trajectory again");
    failures_ = 0;
    return;
  }
  if (state_ == PlannerState::kTrack && ++failures_ >= config_.max_plan_failures)
    enter(PlannerState::kHover, "no feasible trajectory " + std::to_string(config_.max_plan_failures) + " times in a row");
}

}  // namespace active_hpe::planning
