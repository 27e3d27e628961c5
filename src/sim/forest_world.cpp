#include "active_hpe/sim/forest_world.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "active_hpe/sim/seeded_uniform.h"

namespace active_hpe::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Cell side of the bucket grid: about one trunk spacing of a dense forest, so a cell holds a few trunks.
constexpr double kBucketCellSize = 1.0;

void require(bool condition, const std::string& field, const std::string& what, double value) {
  if (!condition) {
    throw std::invalid_argument("ForestConfig." + field + " " + what + ", got " + std::to_string(value));
  }
}

bool isBetterHit(const std::optional<double>& candidate, const std::optional<double>& best) {
  return candidate && (!best || *candidate < *best);
}

// First root t >= 0 of |o + t d|^2 = r^2 in 2-D or 3-D (a, b, c of a t^2 + b t + c), if any.
std::optional<double> entryRoot(double a, double b, double c) {
  if (a <= 0.0) return std::nullopt;
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return std::nullopt;
  const double t = (-b - std::sqrt(discriminant)) / (2.0 * a);
  if (t < 0.0) return std::nullopt;
  return t;
}

}  // namespace

void ForestConfig::validate() const {
  require(std::isfinite(size_x) && size_x > 0.0, "size_x", "must be > 0", size_x);
  require(std::isfinite(size_y) && size_y > 0.0, "size_y", "must be > 0", size_y);
  require(std::isfinite(trunks_per_square_metre) && trunks_per_square_metre >= 0.0, "trunks_per_square_metre",
          "must be >= 0", trunks_per_square_metre);
  require(min_radius > 0.0, "min_radius", "must be > 0", min_radius);
  require(std::isfinite(max_radius) && max_radius >= min_radius, "max_radius", "must be >= min_radius", max_radius);
  require(min_height > 0.0, "min_height", "must be > 0", min_height);
  require(std::isfinite(max_height) && max_height >= min_height, "max_height", "must be >= min_height", max_height);
  require(std::isfinite(clearing_radius) && clearing_radius >= 0.0, "clearing_radius", "must be >= 0",
          clearing_radius);
  require(std::isfinite(min_trunk_gap) && min_trunk_gap >= 0.0, "min_trunk_gap", "must be >= 0", min_trunk_gap);
  require(std::isfinite(path_half_width) && path_half_width >= 0.0, "path_half_width", "must be >= 0",
          path_half_width);
  require(std::isfinite(path_heading), "path_heading", "must be finite", path_heading);
  require(canopy_probability >= 0.0 && canopy_probability <= 1.0, "canopy_probability", "must be in [0, 1]",
          canopy_probability);
  require(min_canopy_radius > 0.0, "min_canopy_radius", "must be > 0", min_canopy_radius);
  require(std::isfinite(max_canopy_radius) && max_canopy_radius >= min_canopy_radius, "max_canopy_radius",
          "must be >= min_canopy_radius", max_canopy_radius);
}

ForestWorld ForestWorld::generate(const ForestConfig& config) {
  config.validate();
  SeededUniform random(config.seed);
  const auto wanted = static_cast<size_t>(std::lround(config.size_x * config.size_y * config.trunks_per_square_metre));
  // Rejection sampling; a bounded number of tries, since a crowded forest may not fit `wanted` trunks.
  const size_t max_attempts = 50 * wanted + 100;
  std::vector<Trunk> trunks;
  std::vector<Canopy> canopies;
  trunks.reserve(wanted);
  const Eigen::Vector2d path_direction(std::cos(config.path_heading), std::sin(config.path_heading));
  for (size_t attempt = 0; attempt < max_attempts && trunks.size() < wanted; ++attempt) {
    Trunk trunk;
    trunk.center.x() = random.uniform(-0.5 * config.size_x, 0.5 * config.size_x);
    trunk.center.y() = random.uniform(-0.5 * config.size_y, 0.5 * config.size_y);
    trunk.radius = random.uniform(config.min_radius, config.max_radius);
    trunk.height = random.uniform(config.min_height, config.max_height);
    const double canopy_draw = random.uniform01();
    const double canopy_radius = random.uniform(config.min_canopy_radius, config.max_canopy_radius);

    // Room left for this obstacle's footprint by the clearing and the walking path.
    double room = trunk.center.norm() - config.clearing_radius;
    if (config.path_half_width > 0.0) {
      const double along = std::max(0.0, trunk.center.dot(path_direction));
      room = std::min(room, (trunk.center - along * path_direction).norm() - config.path_half_width);
    }
    if (room < trunk.radius) continue;
    const bool too_close = std::any_of(trunks.begin(), trunks.end(), [&](const Trunk& other) {
      return (other.center - trunk.center).norm() < other.radius + trunk.radius + config.min_trunk_gap;
    });
    if (too_close) continue;
    trunks.push_back(trunk);
    // The canopy shrinks rather than reach into the clearing or the path; one thinner than its trunk
    // is left out.
    const double fitted_radius = std::min(canopy_radius, room);
    if (canopy_draw < config.canopy_probability && fitted_radius > trunk.radius) {
      canopies.push_back({Eigen::Vector3d(trunk.center.x(), trunk.center.y(), trunk.height), fitted_radius});
    }
  }
  return ForestWorld(std::move(trunks), std::move(canopies));
}

ForestWorld::ForestWorld(std::vector<Trunk> trunks) : ForestWorld(std::move(trunks), {}) {}

ForestWorld::ForestWorld(std::vector<Trunk> trunks, std::vector<Canopy> canopies)
    : trunks_(std::move(trunks)), canopies_(std::move(canopies)) {
  for (const Trunk& t : trunks_) {
    if (!(t.radius > 0.0) || !(t.height > 0.0) || !t.center.allFinite()) {
      throw std::invalid_argument("ForestWorld: a trunk needs a finite centre and radius, height > 0");
    }
  }
  for (const Canopy& c : canopies_) {
    if (!(c.radius > 0.0) || !c.center.allFinite()) {
      throw std::invalid_argument("ForestWorld: a canopy needs a finite centre and radius > 0");
    }
  }
  buildBuckets();
}

void ForestWorld::buildBuckets() {
  if (trunks_.empty() && canopies_.empty()) return;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(kInfinity);
  Eigen::Vector2d high = -low;
  auto extend = [&](const Eigen::Vector2d& center, double radius) {
    low = low.cwiseMin(center - Eigen::Vector2d::Constant(radius));
    high = high.cwiseMax(center + Eigen::Vector2d::Constant(radius));
    max_footprint_radius_ = std::max(max_footprint_radius_, radius);
  };
  for (const Trunk& t : trunks_) extend(t.center, t.radius);
  for (const Canopy& c : canopies_) extend(c.center.head<2>(), c.radius);

  cell_size_ = kBucketCellSize;
  grid_origin_ = low;
  nx_ = std::max(1, static_cast<int>(std::ceil((high.x() - low.x()) / cell_size_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((high.y() - low.y()) / cell_size_)));
  cells_.assign(static_cast<size_t>(nx_) * ny_, Cell{});

  // Every cell overlapped by a footprint's bounding square (a superset of the disk: exact enough).
  auto insert = [&](const Eigen::Vector2d& center, double radius, auto member, int index) {
    const int x0 = std::clamp(static_cast<int>(std::floor((center.x() - radius - low.x()) / cell_size_)), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>(std::floor((center.x() + radius - low.x()) / cell_size_)), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor((center.y() - radius - low.y()) / cell_size_)), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>(std::floor((center.y() + radius - low.y()) / cell_size_)), 0, ny_ - 1);
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) (cells_[static_cast<size_t>(iy) * nx_ + ix].*member).push_back(index);
    }
  };
  for (size_t i = 0; i < trunks_.size(); ++i) insert(trunks_[i].center, trunks_[i].radius, &Cell::trunks, static_cast<int>(i));
  for (size_t i = 0; i < canopies_.size(); ++i) {
    insert(canopies_[i].center.head<2>(), canopies_[i].radius, &Cell::canopies, static_cast<int>(i));
  }
}

double signedDistance(const Trunk& trunk, const Eigen::Vector3d& p) {
  // Capped cylinder from z = 0 to height: radial and axial distances combined (exact SDF).
  const double radial = (p.head<2>() - trunk.center).norm() - trunk.radius;
  const double axial = std::abs(p.z() - 0.5 * trunk.height) - 0.5 * trunk.height;
  const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  return std::min(std::max(radial, axial), 0.0) + outside;
}

double signedDistance(const Canopy& canopy, const Eigen::Vector3d& p) {
  return (p - canopy.center).norm() - canopy.radius;
}

std::optional<double> intersectRay(const Trunk& trunk, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                   double max_range) {
  const Eigen::Vector2d offset = origin.head<2>() - trunk.center;
  const Eigen::Vector2d dir_xy = unit_dir.head<2>();
  const double radius_sq = trunk.radius * trunk.radius;
  if (offset.squaredNorm() <= radius_sq && origin.z() >= 0.0 && origin.z() <= trunk.height) return 0.0;

  std::optional<double> best;
  // The side wall, entered from outside.
  const auto side = entryRoot(dir_xy.squaredNorm(), 2.0 * offset.dot(dir_xy), offset.squaredNorm() - radius_sq);
  if (side) {
    const double z = origin.z() + *side * unit_dir.z();
    if (z >= 0.0 && z <= trunk.height) best = side;
  }
  // The top cap, entered from above (the bottom cap lies on the ground, which the caller handles).
  if (unit_dir.z() < 0.0 && origin.z() > trunk.height) {
    const double t = (trunk.height - origin.z()) / unit_dir.z();
    if ((offset + t * dir_xy).squaredNorm() <= radius_sq && isBetterHit(t, best)) best = t;
  }
  if (best && *best > max_range) return std::nullopt;
  return best;
}

std::optional<double> intersectRay(const Canopy& canopy, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                   double max_range) {
  const Eigen::Vector3d offset = origin - canopy.center;
  const double c = offset.squaredNorm() - canopy.radius * canopy.radius;
  if (c <= 0.0) return 0.0;
  const auto t = entryRoot(1.0, 2.0 * offset.dot(unit_dir), c);
  if (t && *t > max_range) return std::nullopt;
  return t;
}

double ForestWorld::distanceToCell(const Cell& c, const Eigen::Vector3d& p) const {
  double best = kInfinity;
  for (int i : c.trunks) best = std::min(best, signedDistance(trunks_[i], p));
  for (int i : c.canopies) best = std::min(best, signedDistance(canopies_[i], p));
  return best;
}

double ForestWorld::distanceToObstacles(const Eigen::Vector3d& p) const {
  if (cells_.empty()) return kInfinity;
  const int cx = static_cast<int>(std::floor((p.x() - grid_origin_.x()) / cell_size_));
  const int cy = static_cast<int>(std::floor((p.y() - grid_origin_.y()) / cell_size_));
  // Rings of cells around p's cell (Chebyshev distance k). Every obstacle is listed in each cell its
  // footprint overlaps, so one not met within rings 0..k has its footprint outside that square and
  // lies at least k cells away horizontally: a lower bound that ends the search.
  const int first_ring = std::max({0, -cx, cx - (nx_ - 1), -cy, cy - (ny_ - 1)});
  const int last_ring = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
  double best = kInfinity;
  for (int k = first_ring; k <= last_ring; ++k) {
    if (k > 0 && best <= (k - 1) * cell_size_) break;
    for (int iy = std::max(0, cy - k); iy <= std::min(ny_ - 1, cy + k); ++iy) {
      const bool edge_row = iy == cy - k || iy == cy + k;
      const int step = edge_row ? 1 : 2 * k;
      for (int ix = cx - k; ix <= cx + k; ix += std::max(step, 1)) {
        if (ix < 0 || ix >= nx_) continue;
        best = std::min(best, distanceToCell(cell(ix, iy), p));
      }
    }
  }
  return best;
}

std::optional<double> ForestWorld::firstHitInCell(const Cell& c, const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& unit_dir, double max_range) const {
  std::optional<double> best;
  for (int i : c.trunks) {
    const auto t = intersectRay(trunks_[i], origin, unit_dir, max_range);
    if (isBetterHit(t, best)) best = t;
  }
  for (int i : c.canopies) {
    const auto t = intersectRay(canopies_[i], origin, unit_dir, max_range);
    if (isBetterHit(t, best)) best = t;
  }
  return best;
}

std::optional<double> ForestWorld::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                           double max_range) const {
  if (!origin.allFinite() || !unit_dir.allFinite() || !(max_range >= 0.0)) return std::nullopt;
  // The ground plane bounds the search.
  std::optional<double> ground;
  if (origin.z() < 0.0) return 0.0;
  if (unit_dir.z() < 0.0) ground = -origin.z() / unit_dir.z();
  const double t_limit = std::min(max_range, ground.value_or(kInfinity));
  const std::optional<double> ground_hit = ground && *ground <= max_range ? ground : std::nullopt;
  if (cells_.empty()) return ground_hit;

  // Clip the ray's horizontal track to the grid (slab method), then walk the cells it crosses (2-D DDA).
  double t_enter = 0.0, t_exit = t_limit;
  for (int axis = 0; axis < 2; ++axis) {
    const double low = grid_origin_[axis];
    const double high = low + (axis == 0 ? nx_ : ny_) * cell_size_;
    if (std::abs(unit_dir[axis]) < 1e-12) {
      if (origin[axis] < low || origin[axis] > high) return ground_hit;
      continue;
    }
    double t0 = (low - origin[axis]) / unit_dir[axis];
    double t1 = (high - origin[axis]) / unit_dir[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
  }
  if (t_enter > t_exit) return ground_hit;

  const Eigen::Vector3d start = origin + t_enter * unit_dir;
  int index[2] = {std::clamp(static_cast<int>(std::floor((start.x() - grid_origin_.x()) / cell_size_)), 0, nx_ - 1),
                  std::clamp(static_cast<int>(std::floor((start.y() - grid_origin_.y()) / cell_size_)), 0, ny_ - 1)};
  const int size[2] = {nx_, ny_};
  int step[2];
  double t_next[2], t_delta[2];
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(unit_dir[axis]) < 1e-12) {
      step[axis] = 0;
      t_next[axis] = t_delta[axis] = kInfinity;
      continue;
    }
    step[axis] = unit_dir[axis] > 0.0 ? 1 : -1;
    const double boundary = grid_origin_[axis] + (index[axis] + (step[axis] > 0 ? 1 : 0)) * cell_size_;
    t_next[axis] = (boundary - origin[axis]) / unit_dir[axis];
    t_delta[axis] = cell_size_ / std::abs(unit_dir[axis]);
  }

  std::optional<double> best;
  while (true) {
    const auto hit = firstHitInCell(cell(index[0], index[1]), origin, unit_dir, t_limit);
    if (isBetterHit(hit, best)) best = hit;
    const double t_cell_exit = std::min(t_next[0], t_next[1]);
    // Every hit before t_cell_exit lies in a cell already visited, so the best one is final.
    if (best && *best <= t_cell_exit) return best;
    if (t_cell_exit > t_exit) break;
    const int axis = t_next[0] < t_next[1] ? 0 : 1;
    index[axis] += step[axis];
    if (index[axis] < 0 || index[axis] >= size[axis]) break;
    t_next[axis] += t_delta[axis];
  }
  return best ? best : ground_hit;
}

namespace {

// The pixels whose rays may meet the box [low, high]: the bounds of its projected corners, the whole
// image when it reaches behind the camera, nothing when it lies wholly behind.
struct ScreenBox {
  int u0, u1, v0, v1;
};

std::optional<ScreenBox> screenBox(const PinholeCamera& camera, const Eigen::Isometry3d& T_camera_world,
                                   const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
  double u_min = kInfinity, u_max = -kInfinity, v_min = kInfinity, v_max = -kInfinity;
  bool in_front = false, behind = false;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner(i & 1 ? high.x() : low.x(), i & 2 ? high.y() : low.y(), i & 4 ? high.z() : low.z());
    const Eigen::Vector3d p = T_camera_world * corner;
    if (p.z() <= 1e-9) {
      behind = true;
      continue;
    }
    in_front = true;
    const double u = camera.fx * p.x() / p.z() + camera.cx, v = camera.fy * p.y() / p.z() + camera.cy;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  if (!in_front) return std::nullopt;
  if (behind) return ScreenBox{0, camera.width - 1, 0, camera.height - 1};
  // One pixel of margin against rounding at the silhouette.
  const ScreenBox box{std::max(0, static_cast<int>(std::floor(u_min)) - 1),
                      std::min(camera.width - 1, static_cast<int>(std::ceil(u_max)) + 1),
                      std::max(0, static_cast<int>(std::floor(v_min)) - 1),
                      std::min(camera.height - 1, static_cast<int>(std::ceil(v_max)) + 1)};
  if (box.u0 > box.u1 || box.v0 > box.v1) return std::nullopt;
  return box;
}

}  // namespace

cv::Mat ForestWorld::renderDepth(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera,
                                 double max_range) const {
  camera.validate();
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Vector3d origin = T_world_camera.translation();
  if (!(max_range > 0.0) || origin.z() < 0.0) return depth;  // nothing in range, or inside the ground
  const Eigen::Matrix3d rotation = T_world_camera.linear();
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();

  // Object order (each obstacle tests only the pixels it may cover), with the same exact ray
  // intersections as raycast(): identical depths, without walking the bucket grid for every pixel.
  struct Candidate {
    const Trunk* trunk;
    const Canopy* canopy;
    ScreenBox box;
    double nearest;  // no hit of this obstacle is closer than this (its distance from the camera)
  };
  // Distance along the longest ray (an image corner) that max_range of depth allows.
  const double corner_x = std::max(std::abs(-0.5 - camera.cx), std::abs(camera.width - 0.5 - camera.cx)) / camera.fx;
  const double corner_y = std::max(std::abs(-0.5 - camera.cy), std::abs(camera.height - 0.5 - camera.cy)) / camera.fy;
  const double farthest = max_range * std::sqrt(corner_x * corner_x + corner_y * corner_y + 1.0);
  std::vector<Candidate> candidates;
  for (const Trunk& t : trunks_) {
    const double nearest = signedDistance(t, origin);
    if (nearest > farthest) continue;
    const auto box = screenBox(camera, T_camera_world, Eigen::Vector3d(t.center.x() - t.radius, t.center.y() - t.radius, 0.0),
                               Eigen::Vector3d(t.center.x() + t.radius, t.center.y() + t.radius, t.height));
    if (box) candidates.push_back({&t, nullptr, *box, nearest});
  }
  for (const Canopy& c : canopies_) {
    const double nearest = signedDistance(c, origin);
    if (nearest > farthest) continue;
    const Eigen::Vector3d extent = Eigen::Vector3d::Constant(c.radius);
    const auto box = screenBox(camera, T_camera_world, c.center - extent, c.center + extent);
    if (box) candidates.push_back({nullptr, &c, *box, nearest});
  }
  // Front to back: a pixel that already sees something nearer than an obstacle skips its test.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.nearest < b.nearest; });

  cv::parallel_for_(cv::Range(0, camera.height), [&](const cv::Range& rows) {
    std::vector<Eigen::Vector3d> directions(camera.width);
    std::vector<double> lengths(camera.width), best(camera.width);
    std::vector<char> hit(camera.width);
    for (int v = rows.start; v < rows.end; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        // The ray's z is 1, so depth = distance / |ray|.
        const Eigen::Vector3d ray = camera.rayThroughPixel(u, v);
        lengths[u] = ray.norm();
        directions[u] = rotation * ray / lengths[u];
        best[u] = max_range * lengths[u];
        hit[u] = false;
        if (directions[u].z() < 0.0) {
          const double ground = -origin.z() / directions[u].z();
          if (ground <= best[u]) {
            best[u] = ground;
            hit[u] = true;
          }
        }
      }
      for (const Candidate& c : candidates) {
        if (v < c.box.v0 || v > c.box.v1) continue;
        for (int u = c.box.u0; u <= c.box.u1; ++u) {
          if (best[u] < c.nearest) continue;
          const auto t = c.trunk ? intersectRay(*c.trunk, origin, directions[u], best[u])
                                 : intersectRay(*c.canopy, origin, directions[u], best[u]);
          if (t && *t <= best[u]) {
            best[u] = *t;
            hit[u] = true;
          }
        }
      }
      float* row = depth.ptr<float>(v);
      for (int u = 0; u < camera.width; ++u) {
        if (hit[u]) row[u] = static_cast<float>(best[u] / lengths[u]);
      }
    }
  });
  return depth;
}

}  // namespace active_hpe::sim
