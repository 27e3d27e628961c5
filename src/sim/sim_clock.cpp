#include "active_hpe/sim/sim_clock.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace active_hpe::sim {
namespace {

constexpr double kStampTolerance = 1e-6;  // s: a stamp this close to a held time is that time

}  // namespace

void SimClockConfig::validate() const {
  if (!(std::isfinite(step) && step > 0.0)) {
    throw std::invalid_argument("SimClockConfig.step must be > 0, got " + std::to_string(step));
  }
  if (!std::isfinite(real_time_factor)) {
    throw std::invalid_argument("SimClockConfig.real_time_factor must be finite, got " + std::to_string(real_time_factor));
  }
  if (max_steps_per_tick < 1) {
    throw std::invalid_argument("SimClockConfig.max_steps_per_tick must be >= 1, got " + std::to_string(max_steps_per_tick));
  }
  if (!(std::isfinite(frame_period) && frame_period > 0.0)) {
    throw std::invalid_argument("SimClockConfig.frame_period must be > 0, got " + std::to_string(frame_period));
  }
  if (lockstep && acknowledgers.empty()) {
    throw std::invalid_argument("SimClockConfig.acknowledgers must name at least one node in lockstep");
  }
  for (const std::string& name : acknowledgers) {
    if (name.empty()) throw std::invalid_argument("SimClockConfig.acknowledgers has an empty name");
  }
  if (!(std::isfinite(command_period) && command_period >= 0.0)) {
    throw std::invalid_argument("SimClockConfig.command_period must be >= 0, got " + std::to_string(command_period));
  }
  const double steps_per_command = command_period / step;
  if (command_period > 0.0 && std::abs(steps_per_command - std::round(steps_per_command)) > 1e-6) {
    throw std::invalid_argument("SimClockConfig.command_period must be a whole number of steps, got " +
                                std::to_string(command_period) + " s for steps of " + std::to_string(step) + " s");
  }
  if (!(std::isfinite(ack_timeout) && ack_timeout > 0.0)) {
    throw std::invalid_argument("SimClockConfig.ack_timeout must be > 0, got " + std::to_string(ack_timeout));
  }
  if (!(std::isfinite(startup_timeout) && startup_timeout > 0.0)) {
    throw std::invalid_argument("SimClockConfig.startup_timeout must be > 0, got " + std::to_string(startup_timeout));
  }
}

SimClock::SimClock(const SimClockConfig& config, double wall_now) : config_(config) {
  config_.validate();
  started_ = !config_.lockstep;
  if (config_.lockstep) {
    for (const std::string& name : config_.acknowledgers) acknowledged_[name] = -1.0;
    if (config_.command_period > 0.0) steps_per_command_ = std::llround(config_.command_period / config_.step);
    waiting_ = true;  // for the acknowledgers to be ready, from now on
    wait_start_ = wall_now;
  }
  rebase(wall_now);
}

void SimClock::rebase(double wall_now) {
  reference_steps_ = steps_;
  reference_wall_ = wall_now;
}

int64_t SimClock::frameBoundary(int64_t frame) const {
  // The epsilon keeps a frame time that is an exact multiple of the step on that step.
  return static_cast<int64_t>(std::ceil(static_cast<double>(frame) * config_.frame_period / config_.step - 1e-6));
}

int64_t SimClock::commandBoundary(int64_t command) const {
  return steps_per_command_ > 0 ? command * steps_per_command_ : std::numeric_limits<int64_t>::max();
}

int64_t SimClock::nextHold() const { return std::min(frameBoundary(next_frame_), commandBoundary(next_command_)); }

bool SimClock::acknowledge(const std::string& who, double frame_time) {
  const auto it = acknowledged_.find(who);
  if (it == acknowledged_.end()) return false;
  it->second = std::max(it->second, frame_time);
  return true;
}

void SimClock::acknowledgeCommand(double command_time) { command_time_ = std::max(command_time_, command_time); }

bool SimClock::acknowledgedBy(double frame_time) const {
  return std::all_of(acknowledged_.begin(), acknowledged_.end(),
                     [frame_time](const auto& entry) { return entry.second >= frame_time - kStampTolerance; });
}

std::vector<std::string> SimClock::unacknowledged() const {
  const double frame_time = started_ ? static_cast<double>(next_frame_) * config_.frame_period : 0.0;
  std::vector<std::string> names;
  for (const auto& [name, time] : acknowledged_) {
    if (time < frame_time - kStampTolerance) names.push_back(name);
  }
  return names;
}

bool SimClock::release(double wall_now) {
  if (!waiting_) {
    waiting_ = true;
    wait_start_ = wall_now;
  }
  const double waited = wall_now - wait_start_;
  const bool starting = !started_;
  if (!started_) {
    if (!acknowledgedBy(0.0) && waited < config_.startup_timeout) return false;
    started_without_ = unacknowledged();
    started_ = true;
  } else {
    const bool at_frame = steps_ >= frameBoundary(next_frame_);
    const bool at_command = steps_ >= commandBoundary(next_command_);
    // The frame is stamped with its own time, up to a step before the held time.
    const bool frame_done = !at_frame || acknowledgedBy(static_cast<double>(next_frame_) * config_.frame_period);
    const bool command_done = !at_command || command_time_ >= time() - kStampTolerance;
    if (!(frame_done && command_done) && waited < config_.ack_timeout) return false;
    if (!frame_done) ++timeouts_;
    if (!command_done) ++command_timeouts_;
    if (at_frame) ++next_frame_;
    if (at_command) ++next_command_;
  }
  waiting_ = false;
  // A frame's or a command's wait is time to catch up on (by at most max_steps_per_tick per tick,
  // never past the next hold): a loop slower than real time then runs at its own pace, instead of
  // adding a paced frame period to every frame's wait. The wait for the start is not.
  if (starting) rebase(wall_now);
  return true;
}

int SimClock::stepsDue(double wall_now) {
  int64_t limit = config_.max_steps_per_tick;
  if (config_.lockstep) {
    if ((!started_ || steps_ >= nextHold()) && !release(wall_now)) return 0;
    limit = std::min(limit, nextHold() - steps_);
  }
  if (config_.real_time_factor <= 0.0) return static_cast<int>(limit);

  // The epsilon keeps an exact multiple of the step from rounding down.
  const double elapsed_steps = config_.real_time_factor * (wall_now - reference_wall_) / config_.step;
  const auto target = reference_steps_ + static_cast<int64_t>(std::floor(elapsed_steps + 1e-6));
  const int64_t due = target - steps_;
  if (due <= 0) return 0;
  if (due > config_.max_steps_per_tick) {
    // Behind the wall clock: take what one tick allows and forget the rest (sim time simply runs slower).
    reference_steps_ = steps_ + limit;
    reference_wall_ = wall_now;
  }
  return static_cast<int>(std::min(due, limit));
}

}  // namespace active_hpe::sim
