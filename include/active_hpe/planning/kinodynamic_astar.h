#pragma once
// Kinodynamic A* (Fast-Planner's front end) over the inflated occupancy grid: states are (position,
// velocity), edges are constant-acceleration motion primitives within the speed and acceleration
// limits (magnitudes, not per axis), an edge costs (|a|^2 + time_weight) * duration, and the
// heuristic is the closed-form double-integrator OBVP cost (admissible; heuristic_weight > 1 makes
// the search greedier, epsilon-admissible). Near the goal an analytic "shot" (the OBVP trajectory)
// to the goal state is tried and accepted when it is collision-free and within the limits. Every
// primitive and the shot are checked against the inflated grid at check_spacing (and, near the
// start, against unobserved space if asked); leaving the window counts as a collision. Memory is
// allocated once, in the constructor.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "active_hpe/mapping/occupancy_grid.h"
#include "active_hpe/planning/double_integrator_obvp.h"
#include "active_hpe/planning/observed_space.h"
#include "active_hpe/planning/subject_keep_out.h"

namespace active_hpe::planning {

struct KinodynamicAstarConfig {
  double max_velocity = 2.0;         // m/s, path speed
  double max_acceleration = 3.0;     // m/s^2, magnitude
  int acceleration_levels = 2;       // inputs: (k / levels) * max_acceleration per axis, |k| <= levels, norm-limited
  std::vector<double> durations{0.3, 0.6};  // s: primitive durations tried for every input (Fast-Planner: max_tau 0.6)
  double time_weight = 10.0;         // rho: weight of time against squared acceleration
  double heuristic_weight = 5.0;     // 1: optimal (admissible heuristic); > 1 (Fast-Planner: 5): faster, greedier
  double state_resolution = 0.2;     // m: positions in one cell are one node (closed set)
  double shot_radius = 5.0;          // m: try the analytic shot from nodes this close to the goal
  int shot_attempts = 4;             // durations tried: optimal * shot_stretch^k, k < shot_attempts
  double shot_stretch = 1.3;
  double horizon = 50.0;             // m from the start: a node beyond it ends the search (partial path)
  int max_nodes = 20000;             // node budget
  double check_spacing = 0.1;        // m between collision checks along a primitive or the shot (keep it below
                                     //   the narrowest inflated obstacle; the back end re-checks densely)
  double sample_interval = 0.2;      // s: at most this between samples of the returned path
  bool unknown_is_free = true;       // plan through unobserved cells (optimistic, like Fast-Planner)
  // With observed_space.enabled, within observed_radius of the start a point is free only where the
  // body's tube around it was observed (observed_space.h, its coarse test): near the vehicle the
  // search keeps to routes a trajectory that must stop before unobserved space can fly; farther,
  // unknown_is_free.
  ObservedSpaceConfig observed_space;
  double observed_radius = 1.5;      // m (braking from 2.5 m/s at 2.7 m/s^2 takes 1.2 m)

  void validate() const;  // throws std::invalid_argument naming the bad field
};

enum class AstarStatus {
  kInvalidInput,     // a non-finite start or goal state
  kReachedGoal,      // the path ends exactly at the goal state
  kReachedHorizon,   // partial path to a node beyond the horizon
  kStartInCollision,
  kGoalInCollision,  // also a goal outside the map
  kNoPath,           // node budget exhausted or search space empty
};

const char* toString(AstarStatus status);

struct AstarResult {
  AstarStatus status = AstarStatus::kNoPath;
  // Uniform samples of the path, both ends included: positions.col(k) at k * sample_interval.
  Eigen::Matrix3Xd positions;
  double sample_interval = 0.0;
  Eigen::Vector3d start_velocity = Eigen::Vector3d::Zero(), start_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_velocity = Eigen::Vector3d::Zero(), end_acceleration = Eigen::Vector3d::Zero();
  double duration = 0.0;
  double cost = 0.0;        // of the path found (the search's own cost)
  int expanded_nodes = 0;
  bool ok() const { return status == AstarStatus::kReachedGoal || status == AstarStatus::kReachedHorizon; }
};

class KinodynamicAstar {
 public:
  explicit KinodynamicAstar(const KinodynamicAstarConfig& config = {});
  const KinodynamicAstarConfig& config() const { return config_; }

  // keep_out (optional, the subject being filmed): the search enters no point closer to the subject's
  // path than its radius, or than the start already is, so that the optimizer starts from a route
  // around the person instead of one through them, which its soft keep-out term could not undo.
  AstarResult search(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& start_position,
                     const Eigen::Vector3d& start_velocity, const Eigen::Vector3d& goal_position,
                     const Eigen::Vector3d& goal_velocity, const SubjectKeepOut* keep_out = nullptr);

  // The heuristic from (p, v) to the goal state: admissible for this search's cost.
  double heuristic(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& goal_position,
                   const Eigen::Vector3d& goal_velocity, double* duration) const;

 private:
  struct Node {
    Eigen::Vector3d position, velocity, input;  // input: the acceleration that led here
    double duration;                            // of that primitive
    double g, f;
    int parent;
    bool closed;
  };
  struct OpenEntry {
    double f;
    int node;
    bool operator>(const OpenEntry& other) const { return f > other.f; }
  };

  // direction: of travel at p (unit, or zero), for the observed-space check.
  bool isFree(const mapping::OccupancyGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& direction) const;
  template <typename Segment>
  bool segmentIsFree(const mapping::OccupancyGrid& grid, const Segment& segment, double length_bound) const;
  bool tryShot(const mapping::OccupancyGrid& grid, const Node& from, const Eigen::Vector3d& goal_position,
               const Eigen::Vector3d& goal_velocity, CubicSegment* shot) const;
  bool shotIsFeasible(const CubicSegment& shot) const;
  bool shotIsFree(const mapping::OccupancyGrid& grid, const CubicSegment& shot, double start_speed,
                  double end_speed) const;
  // Node lookup by state cell: returns the node index or -1; insert stores it.
  std::int64_t cellKey(const Eigen::Vector3d& p) const;
  std::size_t homeSlot(std::int64_t key) const;  // where the key's probe sequence starts
  int findNode(std::int64_t key) const;
  void insertNode(std::int64_t key, int node);
  AstarResult buildResult(AstarStatus status, int last_node, const CubicSegment* shot) const;

  KinodynamicAstarConfig config_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();  // of the current search
  const SubjectKeepOut* keep_out_ = nullptr;          // of the current search
  double keep_out_distance_ = 0.0;                    // m: points closer to the subject's path are not free
  std::vector<Eigen::Vector3d> inputs_;
  std::vector<Node> nodes_;
  int node_count_ = 0;
  std::vector<OpenEntry> open_;
  // Open-addressing hash table from cell key to node, cleared in O(1) by bumping the generation.
  std::vector<std::int64_t> table_keys_;
  std::vector<int> table_nodes_;
  std::vector<std::uint32_t> table_generation_;
  std::uint32_t generation_ = 0;
  std::size_t table_mask_ = 0;
  int table_shift_ = 63;  // 64 - log2(table size)
};

}  // namespace active_hpe::planning
