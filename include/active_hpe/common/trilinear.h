#pragma once
// Trilinear interpolation of a value stored at the voxel centres of a dense box of cells, with its
// gradient: the ESDF and the P-ESDF are read this way. Cell i of an axis has its centre at
// (origin + i + 0.5) * resolution. A query outside the box takes the value at the nearest point of the
// box, with no slope across the border. The box needs at least 2 cells per axis.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace active_hpe {

struct VoxelBox {
  double resolution = 1.0;
  Eigen::Vector3i origin = Eigen::Vector3i::Zero();  // global index of the first cell
  Eigen::Vector3i cells = Eigen::Vector3i::Zero();   // cells per axis

  // Storage index of a box coordinate, x-major then y then z.
  size_t index(int x, int y, int z) const { return (static_cast<size_t>(x) * cells.y() + y) * cells.z() + z; }
  Eigen::Vector3d cellCentre(int x, int y, int z) const {
    return (origin.cast<double>() + Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5)) * resolution;
  }
};

// at(x, y, z) returns the value of a box coordinate.
template <typename ValueAt>
double interpolateTrilinear(const VoxelBox& box, const Eigen::Vector3d& p, const ValueAt& at, Eigen::Vector3d* gradient) {
  Eigen::Vector3d c = p / box.resolution - box.origin.cast<double>() - Eigen::Vector3d::Constant(0.5);
  Eigen::Vector3i i0;
  Eigen::Vector3d f;
  Eigen::Vector3d inside = Eigen::Vector3d::Ones();  // 0 where the query was clamped: no slope there
  for (int a = 0; a < 3; ++a) {
    const double hi = box.cells[a] - 1;
    if (c[a] < 0.0 || c[a] > hi) inside[a] = 0.0;
    c[a] = std::clamp(c[a], 0.0, hi);
    i0[a] = std::min(static_cast<int>(std::floor(c[a])), box.cells[a] - 2);
    f[a] = c[a] - i0[a];
  }
  double v[2][2][2];
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz) v[dx][dy][dz] = at(i0.x() + dx, i0.y() + dy, i0.z() + dz);
  // Along z, then y, then x.
  double vz[2][2];
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy) vz[dx][dy] = v[dx][dy][0] * (1 - f.z()) + v[dx][dy][1] * f.z();
  const double vy0 = vz[0][0] * (1 - f.y()) + vz[0][1] * f.y();
  const double vy1 = vz[1][0] * (1 - f.y()) + vz[1][1] * f.y();
  if (gradient) {
    const double dz00 = v[0][0][1] - v[0][0][0], dz01 = v[0][1][1] - v[0][1][0];
    const double dz10 = v[1][0][1] - v[1][0][0], dz11 = v[1][1][1] - v[1][1][0];
    const double gz = (1 - f.x()) * ((1 - f.y()) * dz00 + f.y() * dz01) + f.x() * ((1 - f.y()) * dz10 + f.y() * dz11);
    const double gy = (1 - f.x()) * (vz[0][1] - vz[0][0]) + f.x() * (vz[1][1] - vz[1][0]);
    const double gx = vy1 - vy0;
    *gradient = Eigen::Vector3d(gx, gy, gz).cwiseProduct(inside) / box.resolution;
  }
  return vy0 * (1 - f.x()) + vy1 * f.x();
}

}  // namespace active_hpe
