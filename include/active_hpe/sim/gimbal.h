#pragma once
// The colour camera's pan-tilt gimbal, stabilised in world as a film drone's three-axis gimbal is: the
// optical axis points at the set-point's world yaw (pan) and pitch below the horizontal, level, whatever
// the body's attitude, and each set-point moves at a limited rate. Panning frees the body's yaw: the
// vehicle can face where it flies (its depth camera sees the way) while the camera frames the subject.

#include <Eigen/Geometry>

namespace active_hpe::sim {

struct GimbalConfig {
  double max_rate = 1.5;      // rad/s of the pitch set-point
  double max_pan_rate = 3.0;  // rad/s of the pan set-point
  double min_pitch = -0.5;    // rad (negative: looking up)
  double max_pitch = 1.4;     // rad (positive: looking down)
  Eigen::Vector3d mount_offset = Eigen::Vector3d(0.1, 0.0, -0.05);  // camera centre in base_link (m)

  void validate() const;
};

// Pitch (positive down, from the horizontal) at which a camera at `camera` looks straight at `target`.
double pitchToward(const Eigen::Vector3d& camera, const Eigen::Vector3d& target);
// World yaw at which a camera at `camera` looks at `target` (seen from above).
double yawToward(const Eigen::Vector3d& camera, const Eigen::Vector3d& target);

// The optical frame (z forward, x right, y down) of a level camera looking at world yaw `yaw` and
// `pitch` below the horizontal, as a rotation from the optical axes to the axes it is expressed in.
Eigen::Matrix3d levelOpticalRotation(double yaw, double pitch);

class Gimbal {
 public:
  explicit Gimbal(const GimbalConfig& config = GimbalConfig{}, double initial_pitch = 0.0, double initial_pan = 0.0);

  // Moves each set-point towards its target (pitch clamped to the limits, pan the short way round)
  // by at most its rate times dt; a non-finite target leaves that axis where it is.
  void step(double target_pitch, double target_pan, double dt);
  double pitch() const { return pitch_; }
  double pan() const { return pan_; }  // world yaw of the optical axis, in (-pi, pi]

  // The optical frame in base_link for a body at `body_orientation` (world).
  Eigen::Isometry3d cameraInBody(const Eigen::Quaterniond& body_orientation) const;

 private:
  GimbalConfig config_;
  double pitch_;
  double pan_;
};

}  // namespace active_hpe::sim
