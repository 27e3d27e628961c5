#include "active_hpe/planning/kinodynamic_astar.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace active_hpe::planning {

namespace {

void requirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("KinodynamicAstarConfig.") + name + " must be finite and > 0, got " +
                                std::to_string(value));
}

// A constant-acceleration primitive.
struct ConstantAcceleration {
  Eigen::Vector3d p0, v0, a;
  double duration;
  Eigen::Vector3d position(double t) const { return p0 + t * (v0 + 0.5 * t * a); }
  Eigen::Vector3d velocity(double t) const { return v0 + t * a; }
};

Eigen::Vector3d unitOrZero(const Eigen::Vector3d& v) {
  return v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero();
}

}  // namespace

void KinodynamicAstarConfig::validate() const {
  requirePositive(max_velocity, "max_velocity");
  requirePositive(max_acceleration, "max_acceleration");
  if (acceleration_levels < 1) throw std::invalid_argument("KinodynamicAstarConfig.acceleration_levels must be >= 1");
  if (durations.empty()) throw std::invalid_argument("KinodynamicAstarConfig.durations must not be empty");
  for (double d : durations) requirePositive(d, "durations[i]");
  requirePositive(time_weight, "time_weight");
  if (!(heuristic_weight >= 1.0)) throw std::invalid_argument("KinodynamicAstarConfig.heuristic_weight must be >= 1");
  requirePositive(state_resolution, "state_resolution");
  requirePositive(shot_radius, "shot_radius");
  if (shot_attempts < 1) throw std::invalid_argument("KinodynamicAstarConfig.shot_attempts must be >= 1");
  if (!(shot_stretch > 1.0)) throw std::invalid_argument("KinodynamicAstarConfig.shot_stretch must be > 1");
  requirePositive(horizon, "horizon");
  if (max_nodes < 1) throw std::invalid_argument("KinodynamicAstarConfig.max_nodes must be >= 1");
  requirePositive(check_spacing, "check_spacing");
  requirePositive(sample_interval, "sample_interval");
  if (!(observed_radius >= 0.0) || !std::isfinite(observed_radius))
    throw std::invalid_argument("KinodynamicAstarConfig.observed_radius must be finite and >= 0");
  observed_space.validate();
}

const char* toString(AstarStatus status) {
  switch (status) {
    case AstarStatus::kInvalidInput: return "non-finite start or goal";
    case AstarStatus::kReachedGoal: return "reached goal";
    case AstarStatus::kReachedHorizon: return "reached horizon";
    case AstarStatus::kStartInCollision: return "start in collision";
    case AstarStatus::kGoalInCollision: return "goal in collision or outside the map";
    case AstarStatus::kNoPath: return "no path within the node budget";
  }
  return "unknown";
}

KinodynamicAstar::KinodynamicAstar(const KinodynamicAstarConfig& config) : config_(config) {
  config_.validate();
  const int levels = config_.acceleration_levels;
  for (int x = -levels; x <= levels; ++x)
    for (int y = -levels; y <= levels; ++y)
      for (int z = -levels; z <= levels; ++z) {
        const Eigen::Vector3d a = Eigen::Vector3d(x, y, z) * (config_.max_acceleration / levels);
        if (a.norm() <= config_.max_acceleration * (1.0 + 1e-9)) inputs_.push_back(a);
      }
  nodes_.resize(config_.max_nodes);
  open_.reserve(static_cast<std::size_t>(config_.max_nodes) * inputs_.size() * config_.durations.size() / 4 + 16);
  std::size_t table_size = 2;
  int table_bits = 1;
  for (; table_size < 2 * static_cast<std::size_t>(config_.max_nodes); table_size <<= 1) ++table_bits;
  table_shift_ = 64 - table_bits;
  table_keys_.resize(table_size);
  table_nodes_.resize(table_size);
  table_generation_.assign(table_size, 0);
  table_mask_ = table_size - 1;
}

bool KinodynamicAstar::isFree(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& direction) const {
  if (!grid.inWindow(p) || grid.isInflatedOccupied(p)) return false;
  if (keep_out_ && keep_out_->horizontalDistance(p) < keep_out_distance_) return false;
  if (config_.observed_space.enabled && (p - start_).norm() <= config_.observed_radius)
    return isObserved(grid, p, direction, start_, config_.observed_space, /*coarse=*/true);
  return config_.unknown_is_free || !grid.isUnknown(p);
}

template <typename Segment>
bool KinodynamicAstar::segmentIsFree(const mapping::OccupancyGrid& grid, const Segment& segment,
                                     double length_bound) const {
  const int steps = std::max(1, static_cast<int>(std::ceil(length_bound / config_.check_spacing)));
  const auto freeAt = [&](int k) {
    const double t = segment.duration * k / steps;
    return isFree(grid, segment.position(t), unitOrZero(segment.velocity(t)));
  };
  // The end first: most segments that are not free end in an obstacle, outside the window or in
  // unobserved space, and one check then spares the walk along them (the answer is the same).
  if (!freeAt(steps)) return false;
  for (int k = 1; k < steps; ++k)
    if (!freeAt(k)) return false;
  return true;
}

double KinodynamicAstar::heuristic(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                   const Eigen::Vector3d& goal_position, const Eigen::Vector3d& goal_velocity,
                                   double* duration) const {
  const double min_duration = (goal_position - p).norm() / config_.max_velocity;
  const ObvpSolution solution =
      solveDoubleIntegratorObvp(p, v, goal_position, goal_velocity, config_.time_weight, min_duration);
  *duration = solution.duration;
  return solution.cost;
}

bool KinodynamicAstar::tryShot(const mapping::OccupancyGrid& grid, const Node& from,
                               const Eigen::Vector3d& goal_position, const Eigen::Vector3d& goal_velocity,
                               CubicSegment* shot) const {
  double optimal_duration;
  heuristic(from.position, from.velocity, goal_position, goal_velocity, &optimal_duration);
  // The unconstrained optimum may exceed the limits (from rest it starts at sqrt(time_weight)
  // m/s^2): slower shots lower both speed and acceleration, so a few stretched durations are tried.
  for (int attempt = 0; attempt < config_.shot_attempts; ++attempt) {
    const double duration = optimal_duration * std::pow(config_.shot_stretch, attempt);
    *shot = doubleIntegratorObvpTrajectory(from.position, from.velocity, goal_position, goal_velocity, duration);
    if (shotIsFeasible(*shot)) return shotIsFree(grid, *shot, from.velocity.norm(), goal_velocity.norm());
  }
  return false;
}

bool KinodynamicAstar::shotIsFeasible(const CubicSegment& shot) const {
  // Acceleration is linear in time: its extremes are at the ends.
  if (shot.acceleration(0.0).norm() > config_.max_acceleration * (1.0 + 1e-9) ||
      shot.acceleration(shot.duration).norm() > config_.max_acceleration * (1.0 + 1e-9))
    return false;
  // Velocity is quadratic: its norm squared is a quartic in t, checked on a fine sampling (the
  // samples are dense enough: 0.01 of the duration).
  for (int k = 1; k < 100; ++k)
    if (shot.velocity(shot.duration * k / 100).norm() > config_.max_velocity * (1.0 + 1e-9)) return false;
  return true;
}

bool KinodynamicAstar::shotIsFree(const mapping::OccupancyGrid& grid, const CubicSegment& shot, double start_speed,
                                  double end_speed) const {
  return segmentIsFree(grid, shot, shot.duration * std::max({start_speed, end_speed, config_.max_velocity}));
}

std::int64_t KinodynamicAstar::cellKey(const Eigen::Vector3d& p) const {
  // 21 bits per axis (+-104 km at 0.1 m) packed into one integer.
  const auto cell = [&](double x) {
    return static_cast<std::int64_t>(std::floor(x / config_.state_resolution)) & ((1 << 21) - 1);
  };
  return (cell(p.x()) << 42) | (cell(p.y()) << 21) | cell(p.z());
}

std::size_t KinodynamicAstar::homeSlot(std::int64_t key) const {
  // Fibonacci hashing: the product's high bits depend on every bit of the key. (Its low bits depend
  // only on the key's low bits, the z cell, which put every node of a height level in one probe chain.)
  return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ULL) >> table_shift_);
}

int KinodynamicAstar::findNode(std::int64_t key) const {
  for (std::size_t slot = homeSlot(key);; slot = (slot + 1) & table_mask_) {
    if (table_generation_[slot] != generation_) return -1;
    if (table_keys_[slot] == key) return table_nodes_[slot];
  }
}

void KinodynamicAstar::insertNode(std::int64_t key, int node) {
  std::size_t slot = homeSlot(key);
  while (table_generation_[slot] == generation_) slot = (slot + 1) & table_mask_;
  table_generation_[slot] = generation_;
  table_keys_[slot] = key;
  table_nodes_[slot] = node;
}

AstarResult KinodynamicAstar::search(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& start_position,
                                     const Eigen::Vector3d& start_velocity, const Eigen::Vector3d& goal_position,
                                     const Eigen::Vector3d& goal_velocity, const SubjectKeepOut* keep_out) {
  if (!start_position.allFinite() || !start_velocity.allFinite() || !goal_position.allFinite() ||
      !goal_velocity.allFinite())
    return buildResult(AstarStatus::kInvalidInput, -1, nullptr);
  start_ = start_position;
  keep_out_ = keep_out;
  // A start the subject has walked up to may only move away: nothing closer than it is now.
  if (keep_out) keep_out_distance_ = std::min(keep_out->radius(), keep_out->horizontalDistance(start_position)) - 1e-6;
  if (!isFree(grid, start_position, unitOrZero(start_velocity)))
    return buildResult(AstarStatus::kStartInCollision, -1, nullptr);
  if (!isFree(grid, goal_position, unitOrZero(goal_velocity)))
    return buildResult(AstarStatus::kGoalInCollision, -1, nullptr);

  if (++generation_ == 0) {  // wrapped: clear the table for real once every 2^32 searches
    std::fill(table_generation_.begin(), table_generation_.end(), 0);
    generation_ = 1;
  }
  open_.clear();
  node_count_ = 0;
  // Writes a node (new or improved) and queues it.
  const auto set_node = [&](int index, const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& input,
                            double duration, double g, int parent) {
    double unused;
    const double f = g + config_.heuristic_weight * heuristic(p, v, goal_position, goal_velocity, &unused);
    nodes_[index] = {p, v, input, duration, g, f, parent, false};
    open_.push_back({f, index});
    std::push_heap(open_.begin(), open_.end(), std::greater<>());
  };
  const auto add_node = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& input,
                            double duration, double g, int parent) {
    set_node(node_count_, p, v, input, duration, g, parent);
    return node_count_++;
  };
  insertNode(cellKey(start_position), add_node(start_position, start_velocity, Eigen::Vector3d::Zero(), 0.0, 0.0, -1));

  int expanded = 0;
  const auto finish = [&](AstarStatus status, int last_node, const CubicSegment* shot) {
    AstarResult result = buildResult(status, last_node, shot);
    result.expanded_nodes = expanded;
    return result;
  };
  CubicSegment shot;
  const double velocity_limit = config_.max_velocity * (1.0 + 1e-9);
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), std::greater<>());
    const OpenEntry entry = open_.back();
    open_.pop_back();
    Node& current = nodes_[entry.node];
    if (current.closed || entry.f > current.f) continue;  // stale duplicate of an improved node
    current.closed = true;
    ++expanded;

    if ((current.position - goal_position).norm() <= config_.shot_radius &&
        tryShot(grid, current, goal_position, goal_velocity, &shot))
      return finish(AstarStatus::kReachedGoal, entry.node, &shot);
    if ((current.position - start_position).norm() >= config_.horizon)
      return finish(AstarStatus::kReachedHorizon, entry.node, nullptr);

    const std::int64_t current_key = cellKey(current.position);
    const Eigen::Vector3d p = current.position, v = current.velocity;
    const double g = current.g;
    const int current_index = entry.node;
    for (const double tau : config_.durations) {
      for (const Eigen::Vector3d& a : inputs_) {
        const Eigen::Vector3d v1 = v + a * tau;
        if (v1.norm() > velocity_limit) continue;  // speed is linear in time: the ends bound it
        const ConstantAcceleration primitive{p, v, a, tau};
        const Eigen::Vector3d p1 = primitive.position(tau);
        const std::int64_t key = cellKey(p1);
        if (key == current_key) continue;
        const int existing = findNode(key);
        if (existing >= 0 && nodes_[existing].closed) continue;
        const double g1 = g + (a.squaredNorm() + config_.time_weight) * tau;
        if (existing >= 0 && g1 >= nodes_[existing].g) continue;
        const double length_bound = tau * (v.norm() + 0.5 * a.norm() * tau);
        if (!segmentIsFree(grid, primitive, length_bound)) continue;
        if (existing >= 0) {
          set_node(existing, p1, v1, a, tau, g1, current_index);
          continue;
        }
        if (node_count_ >= config_.max_nodes) return finish(AstarStatus::kNoPath, -1, nullptr);
        insertNode(key, add_node(p1, v1, a, tau, g1, current_index));
      }
    }
  }
  return finish(AstarStatus::kNoPath, -1, nullptr);
}

AstarResult KinodynamicAstar::buildResult(AstarStatus status, int last_node, const CubicSegment* shot) const {
  AstarResult result;
  result.status = status;
  if (last_node < 0) return result;

  // The chain of primitives from the start, then the shot.
  std::vector<CubicSegment> segments;
  for (int n = last_node; nodes_[n].parent >= 0; n = nodes_[n].parent) {
    const Node& parent = nodes_[nodes_[n].parent];
    segments.push_back({parent.position, parent.velocity, nodes_[n].input, Eigen::Vector3d::Zero(), nodes_[n].duration});
  }
  std::reverse(segments.begin(), segments.end());
  result.cost = nodes_[last_node].g;
  if (shot != nullptr) {
    segments.push_back(*shot);
    result.cost += shot->jerk.squaredNorm() * std::pow(shot->duration, 3) / 3.0 +
                   shot->a0.dot(shot->jerk) * shot->duration * shot->duration +
                   shot->a0.squaredNorm() * shot->duration + config_.time_weight * shot->duration;
  }
  if (segments.empty()) {  // the start itself is the end: one stationary segment
    const Node& start = nodes_[last_node];
    segments.push_back({start.position, start.velocity, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0});
  }
  for (const CubicSegment& s : segments) result.duration += s.duration;

  // Uniform samples at the largest interval <= sample_interval that divides the duration.
  const int intervals = std::max(1, static_cast<int>(std::ceil(result.duration / config_.sample_interval - 1e-9)));
  result.sample_interval = result.duration > 0.0 ? result.duration / intervals : config_.sample_interval;
  result.positions.resize(3, intervals + 1);
  std::size_t segment = 0;
  double segment_start = 0.0;
  for (int k = 0; k <= intervals; ++k) {
    const double t = std::min(k * result.sample_interval, result.duration);
    while (segment + 1 < segments.size() && t > segment_start + segments[segment].duration) {
      segment_start += segments[segment].duration;
      ++segment;
    }
    result.positions.col(k) = segments[segment].position(std::min(t - segment_start, segments[segment].duration));
  }
  const CubicSegment& first = segments.front();
  const CubicSegment& last = segments.back();
  result.start_velocity = first.v0;
  result.start_acceleration = first.a0;
  result.end_velocity = last.velocity(last.duration);
  result.end_acceleration = last.acceleration(last.duration);
  return result;
}

}  // namespace active_hpe::planning
