#include "active_hpe/sim/sim_clock.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace active_hpe::sim {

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
  if (!(std::isfinite(ack_timeout) && ack_timeout > 0.0)) {
    throw std::invalid_argument("SimClockConfig.ack_timeout must be > 0, got " + std::to_string(ack_timeout));
  }
}

SimClock::SimClock(const SimClockConfig& config, double wall_now) : config_(config) {
  config_.validate();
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

void SimClock::acknowledge(double frame_time) { acknowledged_time_ = std::max(acknowledged_time_, frame_time); }

int SimClock::stepsDue(double wall_now) {
  int64_t limit = config_.max_steps_per_tick;
  if (config_.lockstep) {
    int64_t boundary = frameBoundary(next_frame_);
    if (steps_ >= boundary) {
      if (!waiting_) {
        waiting_ = true;
        wait_start_ = wall_now;
      }
      // The frame is stamped with its own time, up to a step before the held time.
      const double frame_time = static_cast<double>(next_frame_) * config_.frame_period;
      const bool acknowledged = acknowledged_time_ >= frame_time - 1e-6;
      const bool timed_out = wall_now - wait_start_ >= config_.ack_timeout;
      if (!acknowledged && !timed_out) return 0;
      if (!acknowledged) ++timeouts_;
      waiting_ = false;
      ++next_frame_;
      boundary = frameBoundary(next_frame_);
      rebase(wall_now);  // the wait is not time to catch up on
    }
    limit = std::min(limit, boundary - steps_);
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
