// occupancy_grid.cc — Log-odds updates along Bresenham rays.
#include "engine/planning/occupancy_grid.h"

#include <algorithm>
#include <cmath>

namespace uavm {

namespace {
// The log-odds of a virtual wall's cell: above any clamp, never updated, stops beams.
constexpr float kPinned = 1e6f;
}  // namespace

int OccupancyGrid::Side(const OccupancyGridParams& params) {
  return std::max(1, static_cast<int>(std::ceil(params.size / params.resolution)));
}

OccupancyGrid::OccupancyGrid(const OccupancyGridParams& params) : params_(params) {
  n_ = Side(params_);
  occupied_above_ = params_.occupied_above;
  free_below_ = params_.free_below;
  logodds_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0f);
  origin_ = -Eigen::Vector2d::Constant(0.5 * n_ * params_.resolution);
}

void OccupancyGrid::Reset(const Eigen::Vector2d& center) {
  std::fill(logodds_.begin(), logodds_.end(), 0.0f);
  origin_ = center - Eigen::Vector2d::Constant(0.5 * n_ * params_.resolution);
  min_ = {1, 1};
  max_ = {0, 0};
}

Cell OccupancyGrid::CellOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - origin_) / params_.resolution;
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

Eigen::Vector2d OccupancyGrid::Center(const Cell& c) const {
  return origin_ + params_.resolution * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
}

void OccupancyGrid::Touch(const Cell& c) {
  if (empty()) {
    min_ = max_ = c;
    return;
  }
  min_ = {std::min(min_.x, c.x), std::min(min_.y, c.y)};
  max_ = {std::max(max_.x, c.x), std::max(max_.y, c.y)};
}

void OccupancyGrid::Add(const Cell& c, float delta) {
  float& l = logodds_[static_cast<std::size_t>(Index(c))];
  if (l >= kPinned) return;
  l = std::clamp(l + delta, static_cast<float>(params_.l_min), static_cast<float>(params_.l_max));
  Touch(c);
}

void OccupancyGrid::Set(const Cell& c, CellState s) {
  if (!Contains(c)) return;
  const float v = s == CellState::kFree ? static_cast<float>(params_.l_min)
                  : s == CellState::kOccupied ? static_cast<float>(params_.l_max)
                                              : 0.0f;
  logodds_[static_cast<std::size_t>(Index(c))] = v;
  Touch(c);
}

void OccupancyGrid::MarkSegmentOccupied(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  TraceLine(CellOf(a), CellOf(b), [&](const Cell& c) {
    if (!Contains(c)) return true;
    logodds_[static_cast<std::size_t>(Index(c))] = kPinned;
    Touch(c);
    return true;
  });
}

// A beam with no return between two that returned (within bridge_angle either side)
// crossed the opening between their returns: the room up to the line joining them is
// free, whatever lies beyond. Returns the range to that line, or 0.
double OccupancyGrid::BridgeRange(const PreparedScan& scan, int i) const {
  const int span = static_cast<int>(params_.bridge_angle / scan.angle_increment);
  int a = -1, b = -1;
  for (int k = 1, j = scan.Prev(i); k <= span && j >= 0; ++k, j = scan.Prev(j))
    if (scan.HasReturn(j)) { a = j; break; }
  for (int k = 1, j = scan.Next(i); k <= span && j >= 0; ++k, j = scan.Next(j))
    if (scan.HasReturn(j)) { b = j; break; }
  if (a < 0 || b < 0) return 0.0;
  const double bearing = scan.Bearing(i);
  const Eigen::Vector2d d(std::cos(bearing), std::sin(bearing));
  const Eigen::Vector2d pa = scan.points[static_cast<std::size_t>(a)], e = scan.points[static_cast<std::size_t>(b)] - pa;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-9) return 0.0;
  const double t = (pa.x() * e.y() - pa.y() * e.x()) / den;
  return t > 0 ? t - params_.resolution : 0.0;
}

void OccupancyGrid::Integrate(const PreparedScan& scan, const Pose& pose) {
  const Cell from = CellOf(pose.position.head<2>());
  if (!Contains(from)) return;
  const BodyToWorld2DTransform to_world(pose);
  const float l_free = static_cast<float>(params_.l_free), l_occ = static_cast<float>(params_.l_occ);
  const float l_min = static_cast<float>(params_.l_min), l_max = static_cast<float>(params_.l_max);
  // How fast each beam leaves the UAV's height as the UAV tilts: the beam at bearing b
  // rises by range * (-sin(pitch) cos(b) + cos(pitch) sin(roll) sin(b)).
  const double sp = std::sin(pose.pitch), cp = std::cos(pose.pitch), sr = std::sin(pose.roll);
  for (int i = 0; i < scan.size(); ++i) {
    double r = 0.0;
    bool hit = false;
    Eigen::Vector2d dir;
    if (scan.HasReturn(i)) {
      r = scan.ranges[static_cast<std::size_t>(i)];
      dir = scan.points[static_cast<std::size_t>(i)] / r;
      hit = r <= params_.max_range;
    } else {  // no return: an opening onto the outside, mostly; only the room side is free
      r = BridgeRange(scan, i);
      if (r <= 0.0) continue;
      dir = {std::cos(scan.Bearing(i)), std::sin(scan.Bearing(i))};
    }
    // A tilted beam meets the floor or a table top far enough out: only what it crossed
    // within max_drop of the UAV's height is trusted, as free.
    const double rise = std::abs(-sp * dir.x() + cp * sr * dir.y());
    if (rise * r > params_.max_drop) {
      r = params_.max_drop / rise;
      hit = false;
    }
    // A return clears up to 1.5 cells short of itself: a beam meeting a wall at a grazing
    // angle must not clear the wall cells its neighbours hit (the face lies on a cell
    // boundary as often as not).
    const double clear_to = hit ? std::max(0.0, r - 1.5 * params_.resolution) : std::min(r, params_.max_range);
    const Cell to = CellOf(to_world(dir * clear_to));
    bool stopped = false;  // at a virtual wall or the square's edge: nothing beyond is seen
    Cell last{-1, -1};     // the last cell cleared: the beam's cells lie in the box of from and it
    TraceLine(from, to, [&](const Cell& c) {
      if (!Contains(c)) {
        stopped = true;
        return false;
      }
      float& l = logodds_[static_cast<std::size_t>(Index(c))];
      if (l >= kPinned) {
        stopped = true;
        return false;
      }
      l = std::clamp(l + l_free, l_min, l_max);
      last = c;
      return true;
    });
    // The touched box grown by the line's two ends, not cell by cell (that was half the
    // cost of mapping a scan): a Bresenham line stays in the box of its ends.
    if (last.x >= 0) {
      Touch(from);
      Touch(last);
    }
    if (hit && !stopped) {
      const Cell end = CellOf(to_world(dir * r));
      if (Contains(end)) Add(end, l_occ);
    }
  }
}

double OccupancyGrid::FreeArea() const {
  if (empty()) return 0.0;
  int count = 0;
  for (int y = min_.y; y <= max_.y; ++y)
    for (int x = min_.x; x <= max_.x; ++x) count += State(Index({x, y})) == CellState::kFree;
  return count * params_.resolution * params_.resolution;
}

double OccupancyGrid::OccupiedArea() const {
  if (empty()) return 0.0;
  int count = 0;
  for (int y = min_.y; y <= max_.y; ++y)
    for (int x = min_.x; x <= max_.x; ++x) count += State(Index({x, y})) == CellState::kOccupied;
  return count * params_.resolution * params_.resolution;
}

}  // namespace uavm
