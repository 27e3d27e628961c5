#pragma once
// The 3-D perception guidance field in the world: PoseErrNet's A x E error map (camera-relative
// azimuth columns, absolute elevation rows; docs/design.md "Hemisphere grid") placed around the subject.
// This is the paper's E -> E^sub -> E^drone: a map cell becomes a direction from the hemisphere's
// centre (the subject's pelvis, where the training views looked) once the bearing of the camera that
// took the image is known, and any world position x is scored by the error of the direction from the
// centre to x, plus a penalty for being outside the preferred band of viewing distances (the map
// only knows directions; without the band, flying away or into the person would cost nothing).

#include <Eigen/Core>

#include <vector>

namespace active_hpe::planning {

struct PerceptionFieldConfig {
  double min_distance = 3.0;  // m: the preferred band of viewing distances from the centre
  double max_distance = 5.0;
  double band_weight = 1.0;   // error added per squared relative distance outside the band
  void validate() const;  // throws std::invalid_argument naming the bad field
};

class PerceptionField {
 public:
  // errors: num_azimuth * elevations.size() values, cell (a, e) at e * num_azimuth + a, in [0, 1].
  // elevations: rad, ascending. centre: the hemisphere's centre in world (the subject's pelvis).
  // camera_bearing: world yaw of the direction from the subject to the camera that took the image
  // (azimuth 0 of the map).
  PerceptionField(int num_azimuth, std::vector<double> elevations, std::vector<float> errors,
                  const Eigen::Vector3d& centre, double camera_bearing, const PerceptionFieldConfig& config = {});

  int numAzimuth() const { return num_azimuth_; }
  int numElevation() const { return static_cast<int>(elevations_.size()); }
  int numCells() const { return static_cast<int>(errors_.size()); }
  double azimuthStep() const;
  const std::vector<double>& elevations() const { return elevations_; }
  const Eigen::Vector3d& centre() const { return centre_; }
  double cameraBearing() const { return camera_bearing_; }
  const PerceptionFieldConfig& config() const { return config_; }

  float cellError(int cell) const { return errors_[cell]; }
  int cellIndex(int azimuth_column, int elevation_row) const { return elevation_row * num_azimuth_ + azimuth_column; }
  int azimuthColumn(int cell) const { return cell % num_azimuth_; }
  int elevationRow(int cell) const { return cell / num_azimuth_; }

  // World yaw of a map column (its direction from the subject, seen from above).
  double worldAzimuth(int azimuth_column) const;
  // The column nearest to a world yaw around the subject.
  int nearestColumn(double world_azimuth) const;
  // Unit vector from the centre towards a cell.
  Eigen::Vector3d cellDirection(int cell) const;
  // The viewpoint of a cell at `distance` from the centre.
  Eigen::Vector3d viewpoint(int cell, double distance) const;
  // The viewpoint at a world yaw around the subject and a row's elevation, `distance` from the centre.
  Eigen::Vector3d viewpointAt(double world_azimuth, int elevation_row, double distance) const;

  // Error seen from world position x: bilinear in (azimuth, elevation) of x - centre, wrapping in
  // azimuth and clamped in elevation, plus band_weight * ((r - band edge) / band edge)^2 outside the
  // distance band. Writes d error / d x if gradient is given.
  double error(const Eigen::Vector3d& x, Eigen::Vector3d* gradient = nullptr) const;
  // error() without the gradient, at the offset from the centre given as a world azimuth, a
  // horizontal distance and a height difference: one azimuth serves a whole vertical column.
  double errorAtOffset(double world_azimuth, double horizontal, double dz) const;
  // The band penalty alone at range r from the centre, with its derivative.
  double bandPenalty(double range, double* derivative = nullptr) const;
  // The same by angles: camera-relative azimuth (rad) and absolute elevation (rad).
  double errorAt(double relative_azimuth, double elevation, double* d_azimuth = nullptr, double* d_elevation = nullptr) const;

  // Cells sorted by error, lowest first (ties: lower index first).
  std::vector<int> cellsByError() const;

 private:
  int num_azimuth_;
  std::vector<double> elevations_;
  std::vector<float> errors_;
  Eigen::Vector3d centre_;
  double camera_bearing_;
  PerceptionFieldConfig config_;
};

}  // namespace active_hpe::planning
