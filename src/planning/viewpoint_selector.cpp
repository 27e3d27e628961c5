#include "active_hpe/planning/viewpoint_selector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace active_hpe::planning {

void ViewpointSelectorConfig::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("ViewpointSelectorConfig." + what);
  };
  require(preferred_distance > 0.0, "preferred_distance must be > 0");
  require(collision_margin >= 0.0, "collision_margin must be >= 0");
  require(subject_clearance >= 0.0, "subject_clearance must be >= 0");
  require(max_height > min_height, "max_height must be > min_height");
  require(switch_gain >= 0.0, "switch_gain must be >= 0");
  require(switch_gain_per_radian >= 0.0 && std::isfinite(switch_gain_per_radian), "switch_gain_per_radian must be >= 0");
  require(!line_of_sight_heights.empty(), "line_of_sight_heights must not be empty");
}

const char* toString(ViewpointStatus status) {
  switch (status) {
    case ViewpointStatus::kValid: return "valid";
    case ViewpointStatus::kInCollision: return "in collision";
    case ViewpointStatus::kOccluded: return "occluded";
    case ViewpointStatus::kUnreachable: return "unreachable";
  }
  return "?";
}

ViewpointSelector::ViewpointSelector(const ViewpointSelectorConfig& config) : config_(config) { config_.validate(); }

bool ViewpointSelector::lineOfSightClear(const Eigen::Vector3d& from, const Eigen::Vector3d& target,
                                         const mapping::OccupancyGrid& grid) const {
  const Eigen::Vector3d ray = target - from;
  const double length = ray.norm() - config_.subject_clearance;
  const double step = 0.5 * grid.resolution();
  for (double s = 0.0; s <= length; s += step)
    if (grid.isOccupied(from + ray * (s / ray.norm()))) return false;
  return true;
}

ViewpointCandidate ViewpointSelector::evaluate(const PerceptionField& field, int cell, const mapping::OccupancyGrid& grid,
                                               const mapping::EsdfMap& esdf) const {
  ViewpointCandidate candidate;
  candidate.cell = cell;
  candidate.error = field.cellError(cell);
  candidate.position = field.viewpoint(cell, config_.preferred_distance);
  candidate.status = check(candidate.position, subjectRoot(field), grid, esdf);
  return candidate;
}

ViewpointStatus ViewpointSelector::check(const Eigen::Vector3d& viewpoint, const Eigen::Vector3d& subject,
                                         const mapping::OccupancyGrid& grid, const mapping::EsdfMap& esdf) const {
  const double height = viewpoint.z();
  if (!grid.inWindow(viewpoint) || height < config_.min_height || height > config_.max_height)
    return ViewpointStatus::kUnreachable;
  if (esdf.distance(viewpoint) < config_.collision_margin || grid.isInflatedOccupied(viewpoint))
    return ViewpointStatus::kInCollision;
  for (double h : config_.line_of_sight_heights)
    if (!lineOfSightClear(viewpoint, subject + Eigen::Vector3d(0.0, 0.0, h), grid)) return ViewpointStatus::kOccluded;
  return ViewpointStatus::kValid;
}

const ViewpointCandidate* ViewpointSelector::cheapestMoveFrom(const ViewpointCandidate& current,
                                                              const Eigen::Vector3d& centre,
                                                              const std::vector<ViewpointCandidate>& candidates,
                                                              double* cost) const {
  const Eigen::Vector3d from = (current.position - centre).normalized();
  const ViewpointCandidate* cheapest = nullptr;
  for (const ViewpointCandidate& c : candidates) {
    if (c.status != ViewpointStatus::kValid || c.cell == current.cell) continue;
    const double turn = std::acos(std::clamp(from.dot((c.position - centre).normalized()), -1.0, 1.0));
    const double c_cost = c.error + config_.switch_gain_per_radian * turn;
    if (!cheapest || c_cost < *cost) {
      cheapest = &c;
      *cost = c_cost;
    }
  }
  return cheapest;
}

ViewpointDecision ViewpointSelector::select(const PerceptionField& field, const mapping::OccupancyGrid& grid,
                                            const mapping::EsdfMap& esdf, double subject_heading) {
  ViewpointDecision decision;
  const std::vector<int> ranking = field.cellsByError();
  std::vector<int> rank_of(ranking.size());
  for (size_t r = 0; r < ranking.size(); ++r) {
    rank_of[ranking[r]] = static_cast<int>(r);
    decision.candidates.push_back(evaluate(field, ranking[r], grid, esdf));
  }
  const ViewpointCandidate* best_valid = nullptr;
  for (const ViewpointCandidate& c : decision.candidates)
    if (c.status == ViewpointStatus::kValid) {
      best_valid = &c;
      break;
    }
  if (!best_valid) {
    current_.reset();
    decision.reason = "no valid viewpoint: every cell is in collision, occluded or unreachable";
    return decision;
  }

  const ViewpointCandidate* chosen = best_valid;
  // The current view stays where it was chosen relative to the subject's heading: each field's cells
  // turn with the camera's bearing, and re-placing the kept view on the nearest cell of every new
  // field would carry it along with the drone flying towards it.
  ViewpointCandidate current;
  if (!current_) {
    decision.reason = "first choice";
  } else {
    const int row = std::min(current_->elevation_row, field.numElevation() - 1);
    const double world_azimuth = subject_heading + current_->azimuth_from_heading;
    current = decision.candidates[rank_of[field.cellIndex(field.nearestColumn(world_azimuth), row)]];
    current.position = field.viewpointAt(world_azimuth, row, config_.preferred_distance);
    current.status = check(current.position, subjectRoot(field), grid, esdf);
    double move_cost = 0.0;
    const ViewpointCandidate* move = cheapestMoveFrom(current, field.centre(), decision.candidates, &move_cost);
    if (current.status != ViewpointStatus::kValid) {
      if (move) chosen = move;  // else the best valid view is the current one's own cell
      decision.reason = std::string("the current view became ") + toString(current.status);
    } else if (best_valid->cell == current.cell) {
      chosen = &current;
      decision.reason = "keeping the current view";
    } else if (current_->fallback && best_valid->error < current.error) {
      decision.reason = "a better view is valid again";
    } else if (move && move_cost < current.error - config_.switch_gain) {
      chosen = move;
      decision.reason = "a clearly better view";
    } else {
      chosen = &current;
      decision.reason = "keeping the current view (hysteresis)";
    }
  }
  if (chosen->cell != ranking.front()) {
    const ViewpointCandidate& best = decision.candidates.front();
    decision.reason += std::string("; the best view is ") + toString(best.status);
  }
  decision.rank = rank_of[chosen->cell];
  decision.chosen = *chosen;
  for (const ViewpointCandidate& c : decision.candidates)
    if (c.status == ViewpointStatus::kValid && c.cell != chosen->cell) {
      decision.second_best = c;
      break;
    }
  // Fallback: some better-ranked view was in collision or occluded when this one was taken, which
  // obstacles and a walking subject can change. One out of reach (above the height limit) stays out
  // of reach: returning to it is no reason to give up the hysteresis.
  bool better_invalid = false;
  for (int r = 0; r < decision.rank; ++r) {
    const ViewpointStatus status = decision.candidates[r].status;
    better_invalid |= status == ViewpointStatus::kInCollision || status == ViewpointStatus::kOccluded;
  }
  const double azimuth_from_heading = chosen == &current
                                          ? current_->azimuth_from_heading
                                          : field.worldAzimuth(field.azimuthColumn(chosen->cell)) - subject_heading;
  current_ = Choice{azimuth_from_heading, field.elevationRow(chosen->cell), better_invalid};
  return decision;
}

}  // namespace active_hpe::planning
