// explored_area.h — How much of each room the UAV's LiDAR saw, measured against the truth.
//
// The simulator's answer to issue 12's "explored floor area >= 95 % of the reachable area
// per room": fed every scan the engine received, with the true pose it was taken from, it
// marks the cells each beam crossed up to its return (a beam without a return marks
// nothing: the mission learnt nothing along it) on a 0.1 m grid of the storey the UAV is
// in. At the end, per storey entered (the space under one ceiling height), from the
// world's geometry alone:
//
//   - the rooms: the free cells just under the ceiling (where door lintels and the wall
//     above windows close every opening), split where the free space is narrower than
//     2 * doorway_half_width (a doorway without a lintel), each free cell given to the
//     room it is nearest to through free space (free space narrower everywhere, a small
//     hut or a corridor, is a room of its own);
//   - the reachable area: at the altitude explored (the median of the UAV's altitudes on
//     that storey), the cells the UAV's centre can reach from where it first was on the
//     storey keeping `clearance` (the bumper's radius: the body's half-diagonal and the
//     bumper's margin) from every solid within the body's height, and the free cells
//     within `clearance` of those through free space (what the body and its margin sweep);
//   - per room with reachable area: reachable_m2, explored_m2 (the reachable cells a beam
//     crossed) and their fraction; the mean of the fractions over those rooms.
//
// docs/summary.md ("explored") gives the definition and why the beams, not the mission's
// own map, are the measure. Per scan the cost is a grid walk per beam (no ray casts), the
// dense beams near the UAV shortened, none for a scan from where the last one was; the
// rooms and the flood fills are computed once, when asked.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/sim/scene.h"
#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"
#include "programs/summary_json.h"

namespace uavm::programs {

struct ExploredAreaOptions {
  double resolution = 0.1;          // [m] cell side
  double clearance = 0.6;           // [m] the UAV's centre from any solid (BumperParams::radius)
  double body_half_height = 0.225;  // [m] solids within this of the altitude explored block the body
  double doorway_half_width = 1.0;  // [m] free space narrower than twice this separates rooms
  double min_room_m2 = 1.0;         // [m^2] narrower parts than that are no room of their own (a niche)
};

// One room of a storey the UAV entered.
struct RoomCoverage {
  int storey = 0;                     // index in the order the storeys were entered
  int room = 0;                       // index within the storey
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // [m] of its reachable cells
  double ceiling_z = 0.0;             // [m] the storey's ceiling
  double altitude = 0.0;              // [m] the altitude explored (median flown on the storey)
  double reachable_m2 = 0.0, explored_m2 = 0.0;
  double fraction = 0.0;              // explored_m2 / reachable_m2
  bool entry = false;                 // the room entered (the first one the UAV was in)
  bool visited = false;               // the UAV's centre was in it at some scan
};

struct ExploredSummary {
  std::vector<RoomCoverage> rooms;    // those with reachable area, by storey then room
  double mean_fraction = 0.0;         // over the rooms; NaN without any
  double reachable_m2 = 0.0, explored_m2 = 0.0;  // over all rooms
  int scans = 0;                      // scans taken inside (under a ceiling)
};

class ExploredArea {
 public:
  ExploredArea(const sim::Scene& scene, const ExploredAreaOptions& options = {});

  // A scan as the engine got it (UAV frame bearings, +inf = no return) and the true pose
  // it was taken from. Ignored outside (no slab or roof within 10 m above the UAV) and in
  // the thickness of a wall (passing an opening).
  void OnScan(const PreparedScan& scan, const Pose& truth);

  // The rooms and their coverage so far (computed again only after new scans).
  const ExploredSummary& Summary() const;

  const ExploredAreaOptions& options() const { return options_; }

 private:
  struct Storey {
    double ceiling_z = 0.0;
    std::vector<std::uint8_t> seen;          // per cell: a beam crossed it
    std::vector<Eigen::Vector2d> positions;  // the UAV's, a scan each, in order
    std::vector<double> altitudes;
    Eigen::Vector2d marked_at = Eigen::Vector2d::Zero();  // where the last scan marked was taken
    int marked_returns = -1;                              // and its returns (-1: none yet)
  };
  static constexpr int kCoarsestStride = 64;  // beams this far apart (and 0) start at the UAV
  // A storey's solids as cells (a cell is a solid's where its centre lies within the
  // solid grown by half a cell, so that a thin slanted wall leaves no gap): at the rooms'
  // slice, in the body's band; and the cells under a slab or roof at the slice.
  struct StoreyCells {
    std::vector<std::uint8_t> blocked_slice, blocked, roofed;
  };
  void Rasterise(double z_slice, double band_lo, double band_hi, StoreyCells* cells) const;
  // The centre of cell k.
  double CellX(std::size_t k) const { return x0_ + (static_cast<double>(k % Width()) + 0.5) * options_.resolution; }
  double CellY(std::size_t k) const { return y0_ + (static_cast<double>(k / Width()) + 0.5) * options_.resolution; }
  std::size_t Width() const { return static_cast<std::size_t>(nx_); }
  // The lowest bottom of a floor slab or ceiling above (x, y, z); NaN for none.
  double CeilingAbove(double x, double y, double z) const;
  int CellOf(double x, double y) const;  // -1 outside the grid
  void MarkBeam(Storey* s, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double start, double range) const;
  void Evaluate(const Storey& s, int index, ExploredSummary* out) const;

  const sim::Scene& scene_;
  ExploredAreaOptions options_;
  double x0_ = 0, y0_ = 0;  // [m] the grid's corner
  int nx_ = 0, ny_ = 0;
  std::vector<Storey> storeys_;
  int scans_ = 0;
  mutable ExploredSummary summary_;
  mutable int summarised_scans_ = -1;
};

// The summary's "explored" object: {rooms: [{storey, room, x, y, ceiling_z_m, altitude_m,
// entry, visited, reachable_m2, explored_m2, fraction}], mean_fraction, reachable_m2, explored_m2,
// scans}.
Json ToJson(const ExploredSummary& s);

namespace explored_detail {
// Squared Euclidean distance [cells^2] of every cell to the nearest cell with
// `source` set (a large value where there is none): Felzenszwalb and Huttenlocher's
// exact transform, rows then columns.
std::vector<float> SquaredDistance(const std::vector<std::uint8_t>& source, int nx, int ny);
}  // namespace explored_detail

}  // namespace uavm::programs
