// occupancy_grid.h — A 2D log-odds occupancy grid built from the planar scans (ours, for
// the frontier exploration the thesis names as the next step in 7.1).
//
// Fixed memory: a square of `size` metres at `resolution`, centred where Reset puts it
// (the mission does so where the UAV enters), allocated once; scans falling outside are
// clipped. Each beam is traced with Bresenham's line from the UAV's cell: the cells it
// crosses get `l_free`, its end cell `l_occ` (a return), clamped to [l_min, l_max]. A beam
// with no return is mostly an open window onto the outside, and free space out there would
// draw the exploration out of the building: it is traced only up to the line joining the
// returns beside it (within `bridge_angle`), the opening's plane, so the room in front of
// an opening is mapped and the opening itself stays unknown.
// Returns beyond `max_range` only clear the first `max_range` metres (far returns at
// grazing angles are the least accurate). The scan plane tilts with the UAV: a beam is
// trusted, as free, only until it has left the UAV's height by `max_drop` (beyond, its
// return may be the floor or a table top), so braking does not paint phantom walls.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm {

struct OccupancyGridParams {
  double resolution = 0.1;  // [m] cell side
  double size = 60.0;       // [m] side of the square mapped
  double l_occ = 0.85;      // log-odds added to a beam's end cell
  double l_free = -0.4;     // log-odds added to the cells a beam crosses
  double l_min = -2.0;      // clamping, so that a moved obstacle can be re-learnt
  double l_max = 3.5;
  double occupied_above = 0.5;  // a cell is occupied above this log-odds ...
  double free_below = -0.3;     // ... free below this, unknown between
  double max_range = 8.0;       // [m] beams are traced this far at most
  double bridge_angle = 0.6;    // [rad] a beam without return is traced to the line of the returns this near
  double max_drop = 0.4;        // [m] a tilted beam is trusted (as free) only until it is this far off the UAV's height
};

enum class CellState : std::uint8_t { kUnknown = 0, kFree, kOccupied };

// A cell index; the grid's cells are row-major, (0, 0) at the south-west corner.
struct Cell {
  int x = 0, y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
};

class OccupancyGrid {
 public:
  explicit OccupancyGrid(const OccupancyGridParams& params = {});
  // The side [cells] of the square `params` allocate: ceil(size / resolution).
  static int Side(const OccupancyGridParams& params);

  // Forgets everything and centres the square on `center` (world frame).
  void Reset(const Eigen::Vector2d& center);
  // One scan (UAV frame, validated) taken at `pose`: free along each beam, occupied at
  // its return.
  void Integrate(const PreparedScan& scan, const Pose& pose);
  // Sets one cell's state outright (tests, and virtual walls such as the entry window).
  void Set(const Cell& c, CellState s);
  // Marks the cells of the segment a-b occupied for good (a virtual wall: scans neither
  // clear it nor map past it, nothing plans through it).
  void MarkSegmentOccupied(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

  int width() const { return n_; }
  int height() const { return n_; }
  double resolution() const { return params_.resolution; }
  const Eigen::Vector2d& origin() const { return origin_; }  // world position of cell (0, 0)'s corner
  bool Contains(const Cell& c) const { return c.x >= 0 && c.y >= 0 && c.x < n_ && c.y < n_; }
  int Index(const Cell& c) const { return c.y * n_ + c.x; }
  Cell CellAt(int index) const { return {index % n_, index / n_}; }
  Cell CellOf(const Eigen::Vector2d& p) const;
  Eigen::Vector2d Center(const Cell& c) const;
  CellState State(int index) const {  // inline: the planner asks ~10^6 times a plan
    const float l = logodds_[static_cast<std::size_t>(index)];
    if (l > occupied_above_) return CellState::kOccupied;
    if (l < free_below_) return CellState::kFree;
    return CellState::kUnknown;
  }
  CellState State(const Cell& c) const { return Contains(c) ? State(Index(c)) : CellState::kUnknown; }
  float LogOdds(int index) const { return logodds_[static_cast<std::size_t>(index)]; }

  // The cells touched so far lie in [min, max] (inclusive); empty() before any.
  bool empty() const { return max_.x < min_.x; }
  const Cell& touched_min() const { return min_; }
  const Cell& touched_max() const { return max_; }
  // Area [m^2] of the free and occupied cells.
  double FreeArea() const;
  double OccupiedArea() const;
  const OccupancyGridParams& params() const { return params_; }

 private:
  void Add(const Cell& c, float delta);
  void Touch(const Cell& c);
  double BridgeRange(const PreparedScan& scan, int i) const;

  OccupancyGridParams params_;
  double occupied_above_ = 0.0, free_below_ = 0.0;  // params_' thresholds, kept beside the cells
  int n_ = 0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<float> logodds_;
  Cell min_{1, 1}, max_{0, 0};
};

// Bresenham's line from a to b (both included), calling f(cell) for each; f returns false
// to stop early.
template <typename F>
void TraceLine(const Cell& a, const Cell& b, F&& f) {
  int x = a.x, y = a.y;
  const int dx = b.x > a.x ? b.x - a.x : a.x - b.x, dy = b.y > a.y ? a.y - b.y : b.y - a.y;
  const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
  int err = dx + dy;
  while (true) {
    if (!f(Cell{x, y})) return;
    if (x == b.x && y == b.y) return;
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x += sx; }
    if (e2 <= dx) { err += dx; y += sy; }
  }
}

}  // namespace uavm
