#pragma once
// The camera's one-axis gimbal: it pitches the camera about base_link's y axis, stabilised against the
// body's own pitch, with a rate-limited set-point, so the subject can be kept centred from any height.

#include <Eigen/Geometry>

namespace active_hpe::sim {

struct GimbalConfig {
  double max_rate = 1.5;    // rad/s of the pitch set-point
  double min_pitch = -0.5;  // rad (negative: looking up)
  double max_pitch = 1.4;   // rad (positive: looking down)
  Eigen::Vector3d mount_offset = Eigen::Vector3d(0.1, 0.0, -0.05);  // camera centre in base_link (m)

  void validate() const;
};

// Pitch (positive down, from the horizontal) at which a camera at `camera` looks straight at `target`.
double pitchToward(const Eigen::Vector3d& camera, const Eigen::Vector3d& target);

// Pitch of a body orientation (ZYX Euler angles, positive nose down).
double bodyPitch(const Eigen::Quaterniond& body_orientation);

class PitchGimbal {
 public:
  explicit PitchGimbal(const GimbalConfig& config = GimbalConfig{}, double initial_pitch = 0.0);

  // Moves the set-point towards target_pitch (clamped to the limits) by at most max_rate * dt.
  void step(double target_pitch, double dt);
  double pitch() const { return pitch_; }

  // The optical camera frame (z forward, x right, y down) in base_link: the joint angle cancels the
  // body's pitch so that the optical axis sits at pitch() below the horizontal (exact without roll).
  Eigen::Isometry3d cameraInBody(const Eigen::Quaterniond& body_orientation) const;

 private:
  GimbalConfig config_;
  double pitch_;
};

}  // namespace active_hpe::sim
