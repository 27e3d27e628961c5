#include "active_hpe/mapping/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace active_hpe::mapping {
namespace {

constexpr float kUnknown = -std::numeric_limits<float>::infinity();

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

int positiveModulo(int a, int n) {
  const int r = a % n;
  return r < 0 ? r + n : r;
}

void requireProbability(double p, const char* name) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument(std::string("OccupancyGridConfig.") + name + " must be in (0, 1), got " +
                                std::to_string(p));
}

// Calls f(global_index) for every cell of the box [lo, hi) (global indices).
template <typename F>
void forEachCellInBox(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, F&& f) {
  for (int x = lo.x(); x < hi.x(); ++x)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int z = lo.z(); z < hi.z(); ++z) f(Eigen::Vector3i(x, y, z));
}

bool inBox(const Eigen::Vector3i& g, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  return (g.array() >= lo.array()).all() && (g.array() < hi.array()).all();
}

// Per axis, the slab of the old window that leaves ([leave_lo, leave_hi)) and the slab of the new
// window that enters ([enter_lo, enter_hi)) when the window moves; they map to the same storage.
struct WindowShift {
  Eigen::Vector3i leave_lo, leave_hi, enter_lo, enter_hi;
};

WindowShift windowShift(const Eigen::Vector3i& old_origin, const Eigen::Vector3i& new_origin,
                        const Eigen::Vector3i& cells) {
  const Eigen::Vector3i old_end = old_origin + cells, new_end = new_origin + cells;
  WindowShift shift;
  for (int a = 0; a < 3; ++a) {
    if (new_origin[a] >= old_origin[a]) {
      shift.leave_lo[a] = old_origin[a];
      shift.leave_hi[a] = std::min(new_origin[a], old_end[a]);
      shift.enter_lo[a] = std::max(old_end[a], new_origin[a]);
      shift.enter_hi[a] = new_end[a];
    } else {
      shift.leave_lo[a] = std::max(new_end[a], old_origin[a]);
      shift.leave_hi[a] = old_end[a];
      shift.enter_lo[a] = new_origin[a];
      shift.enter_hi[a] = std::min(old_origin[a], new_end[a]);
    }
  }
  return shift;
}

// f(g) for every cell g of the box [box_lo, box_hi) that lies in the slab of at least one axis a
// (slab_lo[a] <= g[a] < slab_hi[a]), each exactly once.
template <typename F>
void forEachInSlabs(const Eigen::Vector3i& box_lo, const Eigen::Vector3i& box_hi, const Eigen::Vector3i& slab_lo,
                    const Eigen::Vector3i& slab_hi, F&& f) {
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3i lo = box_lo, hi = box_hi;
    lo[a] = std::max(lo[a], slab_lo[a]);
    hi[a] = std::min(hi[a], slab_hi[a]);
    forEachCellInBox(lo, hi, [&](const Eigen::Vector3i& g) {
      for (int b = 0; b < a; ++b)
        if (g[b] >= slab_lo[b] && g[b] < slab_hi[b]) return;  // visited with slab b
      f(g);
    });
  }
}

}  // namespace

void OccupancyGridConfig::validate() const {
  if (!(resolution > 0.0 && std::isfinite(resolution)))
    throw std::invalid_argument("OccupancyGridConfig.resolution must be > 0, got " + std::to_string(resolution));
  for (int a = 0; a < 3; ++a) {
    if (!(window_size[a] >= 2.0 * resolution && std::isfinite(window_size[a])))
      throw std::invalid_argument("OccupancyGridConfig.window_size must be at least two cells per axis, got " +
                                  std::to_string(window_size[a]) + " on axis " + std::to_string(a));
  }
  const Eigen::Vector3d cells = (window_size / resolution).array().round();
  if (cells.prod() > double(1 << 30))
    throw std::invalid_argument("OccupancyGridConfig.window_size holds too many cells (" +
                                std::to_string(cells.prod()) + ")");
  requireProbability(probability_hit, "probability_hit");
  requireProbability(probability_miss, "probability_miss");
  requireProbability(clamp_min, "clamp_min");
  requireProbability(clamp_max, "clamp_max");
  requireProbability(occupancy_threshold, "occupancy_threshold");
  if (!(probability_hit > 0.5))
    throw std::invalid_argument("OccupancyGridConfig.probability_hit must be > 0.5, got " + std::to_string(probability_hit));
  if (!(probability_miss < 0.5))
    throw std::invalid_argument("OccupancyGridConfig.probability_miss must be < 0.5, got " + std::to_string(probability_miss));
  if (!(clamp_min < occupancy_threshold && occupancy_threshold <= clamp_max))
    throw std::invalid_argument("OccupancyGridConfig.occupancy_threshold must lie in (clamp_min, clamp_max], got " +
                                std::to_string(occupancy_threshold));
  if (!(sensor_clear_radius >= 0.0 && sensor_clear_radius <= 16.0 * resolution))
    throw std::invalid_argument("OccupancyGridConfig.sensor_clear_radius must be in [0, 16 * resolution], got " +
                                std::to_string(sensor_clear_radius));
  // The inflation count of a cell is 16 bits: at most ~17000 cells in a sphere of 16 cells radius.
  if (!(inflation_radius >= 0.0 && inflation_radius <= 16.0 * resolution))
    throw std::invalid_argument("OccupancyGridConfig.inflation_radius must be in [0, 16 * resolution], got " +
                                std::to_string(inflation_radius));
}

OccupancyGrid::OccupancyGrid(const OccupancyGridConfig& config) : config_(config) {
  config_.validate();
  log_odds_hit_ = logit(config_.probability_hit);
  log_odds_miss_ = logit(config_.probability_miss);
  log_odds_min_ = logit(config_.clamp_min);
  log_odds_max_ = logit(config_.clamp_max);
  log_odds_occupied_ = logit(config_.occupancy_threshold);

  const double reach_cells = config_.inflation_radius / config_.resolution;
  inflation_reach_ = static_cast<int>(std::floor(reach_cells + 1e-9));
  for (int dx = -inflation_reach_; dx <= inflation_reach_; ++dx)
    for (int dy = -inflation_reach_; dy <= inflation_reach_; ++dy)
      for (int dz = -inflation_reach_; dz <= inflation_reach_; ++dz)
        if (dx * dx + dy * dy + dz * dz <= reach_cells * reach_cells + 1e-9) inflation_offsets_.emplace_back(dx, dy, dz);

  window_cells_ = (config_.window_size / config_.resolution).array().round().cast<int>();
  window_origin_ = -window_cells_ / 2;
  ring_offset_ = Eigen::Vector3i(positiveModulo(window_origin_.x(), window_cells_.x()),
                                 positiveModulo(window_origin_.y(), window_cells_.y()),
                                 positiveModulo(window_origin_.z(), window_cells_.z()));
  log_odds_.assign(numCells(), kUnknown);
  inflation_count_.assign(numCells(), 0);
}

Eigen::Vector3i OccupancyGrid::globalIndex(const Eigen::Vector3d& p) const {
  // Clamped so that far-away or non-finite points give an index outside any window instead of UB.
  const Eigen::Vector3d cell = (p / config_.resolution).array().floor().max(-1e9).min(1e9);
  return cell.cast<int>();
}

Eigen::Vector3d OccupancyGrid::cellCentre(const Eigen::Vector3i& global_index) const {
  return (global_index.cast<double>().array() + 0.5) * config_.resolution;
}

bool OccupancyGrid::inWindowCell(const Eigen::Vector3i& global_index) const {
  return inBox(global_index, window_origin_, window_origin_ + window_cells_);
}

bool OccupancyGrid::inWindow(const Eigen::Vector3d& p) const {
  return p.allFinite() && inWindowCell(globalIndex(p));
}

int OccupancyGrid::storageIndex(const Eigen::Vector3i& w) const {
  Eigen::Vector3i s = w + ring_offset_;
  for (int a = 0; a < 3; ++a)
    if (s[a] >= window_cells_[a]) s[a] -= window_cells_[a];
  return (s.x() * window_cells_.y() + s.y()) * window_cells_.z() + s.z();
}

Eigen::Vector3i OccupancyGrid::windowCoordinateOfStorage(int storage_index) const {
  const int nz = window_cells_.z(), ny = window_cells_.y();
  Eigen::Vector3i w(storage_index / (ny * nz), (storage_index / nz) % ny, storage_index % nz);
  w -= ring_offset_;
  for (int a = 0; a < 3; ++a)
    if (w[a] < 0) w[a] += window_cells_[a];
  return w;
}

bool OccupancyGrid::isOccupiedCell(const Eigen::Vector3i& g) const {
  return inWindowCell(g) && log_odds_[storageIndex(g - window_origin_)] >= log_odds_occupied_;
}

bool OccupancyGrid::isInflatedOccupiedCell(const Eigen::Vector3i& g) const {
  return inWindowCell(g) && inflation_count_[storageIndex(g - window_origin_)] > 0;
}

bool OccupancyGrid::isUnknownCell(const Eigen::Vector3i& g) const {
  return !inWindowCell(g) || log_odds_[storageIndex(g - window_origin_)] == kUnknown;
}

bool OccupancyGrid::isOccupied(const Eigen::Vector3d& p) const { return p.allFinite() && isOccupiedCell(globalIndex(p)); }

bool OccupancyGrid::isInflatedOccupied(const Eigen::Vector3d& p) const {
  return p.allFinite() && isInflatedOccupiedCell(globalIndex(p));
}

bool OccupancyGrid::isUnknown(const Eigen::Vector3d& p) const { return !p.allFinite() || isUnknownCell(globalIndex(p)); }

bool OccupancyGrid::isObservedFree(const Eigen::Vector3d& p) const {
  if (!inWindow(p)) return false;
  const float l = log_odds_[storageIndex(globalIndex(p) - window_origin_)];
  return l != kUnknown && l < 0.0f;
}

std::optional<double> OccupancyGrid::occupancyProbability(const Eigen::Vector3d& p) const {
  if (!inWindow(p)) return std::nullopt;
  const float l = log_odds_[storageIndex(globalIndex(p) - window_origin_)];
  if (l == kUnknown) return std::nullopt;
  return 1.0 / (1.0 + std::exp(-double(l)));
}

void OccupancyGrid::setOccupied(const Eigen::Vector3d& p) {
  if (inWindow(p)) setLogOdds(storageIndex(globalIndex(p) - window_origin_), log_odds_max_);
}

void OccupancyGrid::setFree(const Eigen::Vector3d& p) {
  if (inWindow(p)) setLogOdds(storageIndex(globalIndex(p) - window_origin_), log_odds_min_);
}

void OccupancyGrid::setLogOdds(int storage_index, float value) {
  float& l = log_odds_[storage_index];
  const bool was_occupied = l >= log_odds_occupied_;
  l = value;
  const bool is_occupied = l >= log_odds_occupied_;
  if (was_occupied != is_occupied) spreadInflation(windowCoordinateOfStorage(storage_index), is_occupied ? 1 : -1);
}

void OccupancyGrid::updateLogOdds(int storage_index, float delta) {
  const float l = log_odds_[storage_index];
  const float prior = l == kUnknown ? 0.0f : l;  // an unknown cell starts at p = 0.5
  setLogOdds(storage_index, std::clamp(prior + delta, log_odds_min_, log_odds_max_));
}

void OccupancyGrid::spreadInflation(const Eigen::Vector3i& w, int sign) {
  for (const Eigen::Vector3i& offset : inflation_offsets_) {
    const Eigen::Vector3i q = w + offset;
    if ((q.array() < 0).any() || (q.array() >= window_cells_.array()).any()) continue;
    inflation_count_[storageIndex(q)] += sign;
  }
}

void OccupancyGrid::startScan() {
  Scan& scan = *scan_;
  if (scan.ray_stamp.size() != log_odds_.size()) {
    scan.ray_stamp.assign(log_odds_.size(), 0);
    scan.hit_stamp.assign(log_odds_.size(), 0);
    scan.end_stamp.assign(log_odds_.size(), 0);
    scan.number = 0;
  }
  if (++scan.number == 0) {  // wrapped after 2^32 scans: old stamps could collide
    std::fill(scan.ray_stamp.begin(), scan.ray_stamp.end(), 0);
    std::fill(scan.hit_stamp.begin(), scan.hit_stamp.end(), 0);
    std::fill(scan.end_stamp.begin(), scan.end_stamp.end(), 0);
    scan.number = 1;
  }
  scan.hit_cells.clear();
  scan.miss_cells.clear();
}

void OccupancyGrid::integrate(const Eigen::Vector3d& sensor_origin, const std::vector<Eigen::Vector3d>& hits,
                              const std::vector<Eigen::Vector3d>& free_ray_ends) {
  if (!sensor_origin.allFinite()) return;
  startScan();
  Scan& scan = *scan_;
  for (const Eigen::Vector3d& p : hits) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3i g = globalIndex(p);
    if (!inWindowCell(g)) continue;
    const int index = storageIndex(g - window_origin_);
    if (scan.hit_stamp[index] == scan.number) continue;
    scan.hit_stamp[index] = scan.number;
    scan.hit_cells.push_back(index);
  }
  const Eigen::Vector3i sensor_cell = globalIndex(sensor_origin);
  const bool sensor_inside = inWindowCell(sensor_cell);
  for (const Eigen::Vector3d& p : hits)
    if (p.allFinite()) traceRay(sensor_origin, sensor_cell, sensor_inside, p, true);
  for (const Eigen::Vector3d& p : free_ray_ends)
    if (p.allFinite()) traceRay(sensor_origin, sensor_cell, sensor_inside, p, false);
  clearAroundSensor(sensor_origin);

  for (int index : scan.miss_cells)
    if (scan.hit_stamp[index] != scan.number) updateLogOdds(index, log_odds_miss_);
  for (int index : scan.hit_cells) updateLogOdds(index, log_odds_hit_);
}

void OccupancyGrid::traceRay(const Eigen::Vector3d& sensor_origin, const Eigen::Vector3i& sensor_cell,
                             bool sensor_inside, const Eigen::Vector3d& end, bool end_is_hit) {
  const double res = config_.resolution;
  const Eigen::Vector3i end_cell = globalIndex(end);
  const bool end_inside = inWindowCell(end_cell);
  const bool skip_end_cell = end_is_hit && end_inside;

  // Walk from the end (the merge key) to the sensor, both clipped to the window (Liang-Barsky) and
  // shrunk a hair so that clipped ends fall inside window cells.
  Eigen::Vector3d from = end, to = sensor_origin;
  Eigen::Vector3i cell = end_cell, last = sensor_cell;
  if (!end_inside || !sensor_inside) {
    const double margin = 1e-6 * res;
    const Eigen::Vector3d lo = windowMinCorner().array() + margin;
    const Eigen::Vector3d hi = windowMaxCorner().array() - margin;
    const Eigen::Vector3d d = end - sensor_origin;
    double t_enter = 0.0, t_exit = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (sensor_origin[a] < lo[a] || sensor_origin[a] > hi[a]) return;
        continue;
      }
      double t0 = (lo[a] - sensor_origin[a]) / d[a];
      double t1 = (hi[a] - sensor_origin[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      t_enter = std::max(t_enter, t0);
      t_exit = std::min(t_exit, t1);
      if (t_enter > t_exit) return;
    }
    from = sensor_origin + t_exit * d;
    to = sensor_origin + t_enter * d;
    cell = globalIndex(from);
    last = globalIndex(to);
  }
  Scan& scan = *scan_;
  if (config_.merge_rays_by_end_cell) {
    if (!inWindowCell(cell)) return;
    const int index = storageIndex(cell - window_origin_);
    if (scan.end_stamp[index] == scan.number) return;  // a ray to this cell was cast already
    scan.end_stamp[index] = scan.number;
  }
  const Eigen::Vector3d dir = to - from;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) {
      step[a] = 1;
      t_max[a] = ((cell[a] + 1) * res - from[a]) / dir[a];
      t_delta[a] = res / dir[a];
    } else if (dir[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (cell[a] * res - from[a]) / dir[a];
      t_delta[a] = -res / dir[a];
    } else {
      step[a] = 0;
      t_max[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }

  const int max_steps = (last - cell).cwiseAbs().sum() + 1;
  for (int i = 0; i < max_steps; ++i) {
    const Eigen::Vector3i w = cell - window_origin_;
    const bool inside = (w.array() >= 0).all() && (w.array() < window_cells_.array()).all();
    if (inside && !(i == 0 && skip_end_cell)) addMiss(storageIndex(w));
    if (cell == last) return;
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    cell[axis] += step[axis];
    t_max[axis] += t_delta[axis];
  }
}

void OccupancyGrid::addMiss(int storage_index) {
  Scan& scan = *scan_;
  if (scan.ray_stamp[storage_index] == scan.number) return;
  scan.ray_stamp[storage_index] = scan.number;
  scan.miss_cells.push_back(storage_index);
}

void OccupancyGrid::clearAroundSensor(const Eigen::Vector3d& sensor_origin) {
  const double radius = config_.sensor_clear_radius;
  if (radius <= 0.0) return;
  const Eigen::Vector3i lo = globalIndex(sensor_origin.array() - radius);
  const Eigen::Vector3i hi = globalIndex(sensor_origin.array() + radius) + Eigen::Vector3i::Ones();
  forEachCellInBox(lo, hi, [&](const Eigen::Vector3i& g) {
    if (inWindowCell(g) && (cellCentre(g) - sensor_origin).norm() <= radius) addMiss(storageIndex(g - window_origin_));
  });
}

void OccupancyGrid::forEachKnownCellLeaving(const Eigen::Vector3d& centre,
                                           const std::function<void(const Eigen::Vector3i&, double)>& visit) const {
  if (!centre.allFinite()) return;
  const Eigen::Vector3i new_origin = globalIndex(centre) - window_cells_ / 2;
  if (new_origin == window_origin_) return;
  const WindowShift shift = windowShift(window_origin_, new_origin, window_cells_);
  forEachInSlabs(window_origin_, window_origin_ + window_cells_, shift.leave_lo, shift.leave_hi,
                 [&](const Eigen::Vector3i& g) {
                   const float l = log_odds_[storageIndex(g - window_origin_)];
                   if (l != kUnknown) visit(g, 1.0 / (1.0 + std::exp(-double(l))));
                 });
}

void OccupancyGrid::moveWindowTo(const Eigen::Vector3d& centre) {
  if (!centre.allFinite()) return;
  const Eigen::Vector3i new_origin = globalIndex(centre) - window_cells_ / 2;
  if (new_origin == window_origin_) return;
  const Eigen::Vector3i old_origin = window_origin_;
  const Eigen::Vector3i old_end = old_origin + window_cells_;
  const Eigen::Vector3i new_end = new_origin + window_cells_;

  const WindowShift shift = windowShift(old_origin, new_origin, window_cells_);
  const Eigen::Vector3i &leave_lo = shift.leave_lo, &leave_hi = shift.leave_hi;
  const Eigen::Vector3i &enter_lo = shift.enter_lo, &enter_hi = shift.enter_hi;

  // 1. Leaving occupied cells take back their inflation (all counts must stay consistent first).
  forEachInSlabs(old_origin, old_end, leave_lo, leave_hi, [&](const Eigen::Vector3i& g) {
    if (log_odds_[storageIndex(g - old_origin)] >= log_odds_occupied_) spreadInflation(g - old_origin, -1);
  });
  // 2. Forget them: their storage becomes the entering cells, unknown.
  forEachInSlabs(old_origin, old_end, leave_lo, leave_hi, [&](const Eigen::Vector3i& g) {
    const int index = storageIndex(g - old_origin);
    log_odds_[index] = kUnknown;
    inflation_count_[index] = 0;
  });
  window_origin_ = new_origin;
  for (int a = 0; a < 3; ++a) ring_offset_[a] = positiveModulo(new_origin[a], window_cells_[a]);
  // 3. Entering cells get the inflation of the occupied cells that stayed within reach of them.
  Eigen::Vector3i band_lo = enter_lo.array() - inflation_reach_;
  Eigen::Vector3i band_hi = enter_hi.array() + inflation_reach_;
  for (int a = 0; a < 3; ++a)
    if (enter_lo[a] >= enter_hi[a]) band_lo[a] = band_hi[a] = enter_lo[a];  // no shift on this axis
  forEachInSlabs(new_origin, new_end, band_lo, band_hi, [&](const Eigen::Vector3i& g) {
    if (log_odds_[storageIndex(g - new_origin)] < log_odds_occupied_) return;
    for (const Eigen::Vector3i& offset : inflation_offsets_) {
      const Eigen::Vector3i q = g + offset;
      if (inBox(q, new_origin, new_end) && !inBox(q, old_origin, old_end)) ++inflation_count_[storageIndex(q - new_origin)];
    }
  });
}

template <typename Keep>
void OccupancyGrid::copyInWindowOrder(Keep keep, std::vector<std::uint8_t>* out_cells) const {
  const int nx = window_cells_.x(), ny = window_cells_.y(), nz = window_cells_.z();
  out_cells->resize(numCells());
  std::uint8_t* out = out_cells->data();
  const int split = nz - ring_offset_.z();  // window z below `split` sits above the ring offset
  for (int x = 0; x < nx; ++x) {
    int sx = x + ring_offset_.x();
    if (sx >= nx) sx -= nx;
    for (int y = 0; y < ny; ++y) {
      int sy = y + ring_offset_.y();
      if (sy >= ny) sy -= ny;
      const float* column = log_odds_.data() + static_cast<size_t>(sx * ny + sy) * nz;
      for (int z = 0; z < split; ++z) *out++ = keep(column[z + ring_offset_.z()]);
      for (int z = split; z < nz; ++z) *out++ = keep(column[z - split]);
    }
  }
}

void OccupancyGrid::copyOccupancy(bool unknown_as_occupied, std::vector<std::uint8_t>* occupancy) const {
  const float occupied = log_odds_occupied_;
  if (unknown_as_occupied)
    copyInWindowOrder([occupied](float l) { return l >= occupied || l == kUnknown; }, occupancy);
  else
    copyInWindowOrder([occupied](float l) { return l >= occupied; }, occupancy);
}

void OccupancyGrid::copyKnown(std::vector<std::uint8_t>* known) const {
  copyInWindowOrder([](float l) { return l != kUnknown; }, known);
}

}  // namespace active_hpe::mapping
