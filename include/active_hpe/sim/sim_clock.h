#pragma once
// Paces simulated time against the wall clock: at a real-time factor (or as fast as possible), never
// building a backlog when the machine cannot keep up. In lockstep mode it makes the closed loop's
// result independent of how fast the machine is:
//  - time 0 is held until every acknowledger has said it is ready (an acknowledgement stamped 0);
//  - every camera frame's time is held until every acknowledger has acknowledged that frame;
//  - with a command period, every multiple of it is held until the position command stamped with
//    that time has arrived, so a command takes effect at the step it was computed for (the
//    simulator-controller handshake of PX4's lockstep).
// A hold that is not released within a wall timeout goes on, and is counted. The wait at a hold is
// caught up on afterwards, up to the real-time factor: a loop that needs longer than a frame period
// per frame runs at its own pace, one that needs less at the real-time factor.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace active_hpe::sim {

struct SimClockConfig {
  double step = 0.002;              // s of simulated time per physics step (500 Hz)
  double real_time_factor = 1.0;    // simulated s per wall s; <= 0: as fast as possible
  int max_steps_per_tick = 200;     // physics steps per wall-timer tick at most
  bool lockstep = false;
  double frame_period = 1.0 / 15.0; // s of simulated time between camera frames (frame k at k * frame_period)
  // Lockstep: the nodes (by name) that acknowledge every frame.
  std::vector<std::string> acknowledgers{"/hpe_node"};
  // Lockstep: s of simulated time between awaited position commands, a multiple of step; 0: commands
  // are taken whenever they arrive.
  double command_period = 0.0;
  double ack_timeout = 1.0;         // wall s to wait for a frame's acknowledgements or a command
  double startup_timeout = 120.0;   // wall s to wait at time 0 for every acknowledger to be ready

  void validate() const;
};

class SimClock {
 public:
  SimClock(const SimClockConfig& config, double wall_now);

  // Physics steps to take now; the caller takes them, then calls advance(n).
  int stepsDue(double wall_now);
  void advance(int steps) { steps_ += steps; }

  // `who` has finished the frame stamped frame_time (simulated s); 0 means ready. False for a name
  // that is not an acknowledger (the acknowledgement is ignored).
  bool acknowledge(const std::string& who, double frame_time);
  // The position command stamped command_time has arrived.
  void acknowledgeCommand(double command_time);

  double time() const { return static_cast<double>(steps_) * config_.step; }
  int64_t steps() const { return steps_; }
  // Lockstep: time 0 has been released (every acknowledger was ready, or the startup timed out).
  bool started() const { return started_; }
  // The acknowledgers that had not said they were ready when the startup timed out.
  const std::vector<std::string>& startedWithout() const { return started_without_; }
  // Held (or about to hold) at a camera frame: time() is the first step at or after the frame's time.
  bool atFrameBoundary() const { return config_.lockstep && steps_ == frameBoundary(next_frame_); }
  bool waitingForAcknowledgement() const { return waiting_; }
  // The acknowledgers that have not yet acknowledged the frame held next (or said ready, before start).
  std::vector<std::string> unacknowledged() const;
  int64_t timeouts() const { return timeouts_; }                  // frames that went on unacknowledged
  int64_t commandTimeouts() const { return command_timeouts_; }   // command times that went on without one

 private:
  void rebase(double wall_now);
  // The first step at or after frame k's time; the step of the m-th command time.
  int64_t frameBoundary(int64_t frame) const;
  int64_t commandBoundary(int64_t command) const;
  int64_t nextHold() const;
  bool acknowledgedBy(double frame_time) const;
  // At a hold: true once it is released (acknowledged, or timed out).
  bool release(double wall_now);

  SimClockConfig config_;
  int64_t steps_ = 0;
  int64_t steps_per_command_ = 0;   // 0: commands are not awaited
  bool started_ = false;
  std::vector<std::string> started_without_;
  int64_t next_frame_ = 1;          // index of the next frame boundary to hold at
  int64_t next_command_ = 1;        // index of the next command time to hold at
  std::map<std::string, double> acknowledged_;  // per acknowledger, the latest frame time
  double command_time_ = -1.0;
  bool waiting_ = false;
  double wait_start_ = 0.0;
  int64_t timeouts_ = 0;
  int64_t command_timeouts_ = 0;
  int64_t reference_steps_ = 0;     // steps_ at reference_wall_
  double reference_wall_ = 0.0;
};

}  // namespace active_hpe::sim
