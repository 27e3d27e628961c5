#pragma once
// Paces simulated time against the wall clock: at a real-time factor (or as fast as possible), never
// building a backlog when the machine cannot keep up, and in lockstep mode holding simulated time at
// every camera frame until the perception pipeline acknowledges that frame (or a wall timeout passes),
// so that results do not depend on how fast the machine is.

#include <cstdint>

namespace active_hpe::sim {

struct SimClockConfig {
  double step = 0.002;              // s of simulated time per physics step (500 Hz)
  double real_time_factor = 1.0;    // simulated s per wall s; <= 0: as fast as possible
  int max_steps_per_tick = 200;     // physics steps per wall-timer tick at most
  bool lockstep = false;
  double frame_period = 1.0 / 15.0; // s of simulated time between camera frames (frame k at k * frame_period)
  double ack_timeout = 1.0;         // wall s to wait for an acknowledgement before going on

  void validate() const;
};

class SimClock {
 public:
  SimClock(const SimClockConfig& config, double wall_now);

  // Physics steps to take now; the caller takes them, then calls advance(n).
  int stepsDue(double wall_now);
  void advance(int steps) { steps_ += steps; }

  // The perception pipeline has finished the frame stamped frame_time (simulated s).
  void acknowledge(double frame_time);

  double time() const { return static_cast<double>(steps_) * config_.step; }
  int64_t steps() const { return steps_; }
  // Held (or about to hold) at a camera frame: time() is the first step at or after the frame's time.
  bool atFrameBoundary() const { return config_.lockstep && steps_ == frameBoundary(next_frame_); }
  bool waitingForAcknowledgement() const { return waiting_; }
  int64_t timeouts() const { return timeouts_; }  // frames that went on without an acknowledgement

 private:
  void rebase(double wall_now);
  // The first step at or after frame k's time.
  int64_t frameBoundary(int64_t frame) const;

  SimClockConfig config_;
  int64_t steps_ = 0;
  int64_t next_frame_ = 1;          // index of the next frame boundary to hold at
  double acknowledged_time_ = -1.0;
  bool waiting_ = false;
  double wait_start_ = 0.0;
  int64_t timeouts_ = 0;
  int64_t reference_steps_ = 0;     // steps_ at reference_wall_
  double reference_wall_ = 0.0;
};

}  // namespace active_hpe::sim
