// frontier_exploration.h — Where to fly next to see what is not mapped yet (ours; thesis
// 7.1 names frontier-based exploration as the next step after wall following).
//
// Frontiers (Yamauchi's idea): free cells next to unknown ones, the edge of what the scans
// have seen (none within two cells of an occupied one: a wall thinned by grazing beams is no edge). Those 8-connected are one cluster; clusters smaller than `min_cluster_cells`
// are noise (a beam that slipped between two others). The planner keeps clear of the
// walls: a cell is traversable when it is free and at least `clearance` from every
// occupied cell (the bumper's radius, which already counts the UAV's half-diagonal, plus
// a margin for tracking), and a step costs more the nearer it passes to a wall than
// `preferred_clearance` (so paths go through the middle of doorways). A Dijkstra search
// from the UAV stops at the first traversable cell within `view_radius` of a cluster: the
// nearest reachable frontier. Its path, shortened where a straight segment stays
// traversable, is the list of waypoints.
//
// A cluster that is still there once the UAV has reached its goal cannot be seen from
// the inside (an opening onto the outside, a gap under furniture): its place is given up
// (`give_up_radius`), so the exploration cannot loop on it. Explored means no reachable
// frontier left; the budget (`budget_m` of flight) ends it early, and says so.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/planning/occupancy_grid.h"

namespace uavm {

struct FrontierParams {
  double clearance = 0.75;           // [m] least distance from an occupied cell to a path
  double preferred_clearance = 1.2;  // [m] paths nearer to a wall than this cost more ...
  double clearance_cost = 4.0;       // ... up to (1 + this) times the length at `clearance`
  int min_cluster_cells = 6;         // smaller frontier clusters are ignored
  double view_radius = 1.5;          // [m] a frontier is visited from a cell this near it
  double reach_radius = 0.4;         // [m] the UAV has reached a goal this near it
  double give_up_radius = 1.6;       // [m] frontiers this near a reached goal are given up (>= view_radius)
  double budget_m = 400.0;           // [m] of flight before the exploration is ended
  double waypoint_spacing = 3.0;     // [m] longest straight leg of a returned path
};

enum class ExplorationStatus : std::uint8_t {
  kGoal = 0,        // a frontier to fly to
  kExplored,        // no reachable frontier left
  kBudgetSpent,     // budget_m flown
  kNotInMap,        // the UAV is outside the mapped square
  kBlocked,         // the UAV's cell is not traversable and no traversable cell is near
};
const char* ToString(ExplorationStatus s);

struct FrontierCluster {
  int cells = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

struct ExplorationPlan {
  ExplorationStatus status = ExplorationStatus::kExplored;
  std::vector<Eigen::Vector2d> waypoints;  // from the UAV (excluded) to the goal cell
  Eigen::Vector2d frontier = Eigen::Vector2d::Zero();  // centroid of the cluster aimed at
  double path_length = 0.0;                // [m]
};

class FrontierExplorer {
 public:
  FrontierExplorer(const OccupancyGridParams& grid = {}, const FrontierParams& params = {});
  // The memory [bytes] an explorer of this grid allocates when made: the grid and its
  // per-cell scratch (what a script is charged for one).
  static std::size_t MemoryBytes(const OccupancyGridParams& grid);

  // Forgets the map and the budget; the map is centred on `center`.
  void Reset(const Eigen::Vector2d& center);
  // A scan and its pose into the map; the flight distance counts towards the budget.
  void Update(const PreparedScan& scan, const Pose& pose);
  // The next frontier from `uav`: the waypoints to it, or why there is none.
  ExplorationPlan Plan(const Eigen::Vector2d& uav);
  // A path through the mapped free space (same clearance) to a traversable cell within
  // `radius` of `target`: back to the entry window. kBlocked when there is none.
  ExplorationPlan PlanTo(const Eigen::Vector2d& uav, const Eigen::Vector2d& target, double radius = 0.5);
  // Frontiers near `p` are no longer aimed at (the UAV could not get there).
  void GiveUp(const Eigen::Vector2d& p);

  // The frontier clusters of the map as of the last Plan (all of them, reachable or not).
  const std::vector<FrontierCluster>& clusters() const { return clusters_; }
  // Free area [m^2] reachable from the UAV (cells the search reached) and frontier cells
  // [count] in reach, as of the last Plan that searched the whole reachable map (no goal
  // left); while goals remain, the map's whole free area and every live cluster's cells.
  double reachable_free_area() const { return reachable_area_; }
  int reachable_frontier_cells() const { return reachable_frontier_cells_; }
  // That area over itself plus the unknown band behind those frontiers (view_radius deep):
  // an estimate while exploring, 1 once no reachable frontier is left.
  double ExploredFraction() const;
  double flown() const { return flown_; }
  const std::vector<Eigen::Vector2d>& given_up() const { return given_up_; }
  OccupancyGrid& grid() { return grid_; }
  const OccupancyGrid& grid() const { return grid_; }
  const FrontierParams& params() const { return params_; }
  // Distance [m] from each cell to the nearest occupied one, as of the last Plan
  // (clamped at preferred_clearance + one cell).
  float ClearanceAt(int index) const { return clearance_[static_cast<std::size_t>(index)]; }
  bool Traversable(int index) const {
    return grid_.State(index) == CellState::kFree && clearance_[static_cast<std::size_t>(index)] >= params_.clearance;
  }

 private:
  struct SearchResult {
    int goal = -1;
    bool complete = true;  // searched everything reachable
    int reached = 0, reached_frontier = 0;
  };
  SearchResult Search(const Cell& start, const Eigen::Vector2d* target, double target_radius);
  void PathTo(int goal, const Eigen::Vector2d& uav, ExplorationPlan* plan) const;
  bool InTouchedBox(const Cell& c) const;
  void ComputeClearance();
  void FindFrontiers();
  void MarkViewpoints();
  bool Frontier(int index) const;
  bool GivenUp(const Eigen::Vector2d& p) const;
  void Shorten(const std::vector<int>& path, std::vector<Eigen::Vector2d>* out) const;
  bool StraightTraversable(const Cell& a, const Cell& b) const;

  OccupancyGrid grid_;
  FrontierParams params_;
  // Per-cell scratch, allocated once and left uninitialised: each use first resets the
  // touched box (so an explorer is cheap to make: pages are only touched where mapped).
  std::unique_ptr<float[]> clearance_;  // [m]
  std::unique_ptr<int[]> cluster_of_;   // cluster index of a frontier cell, -1, -2
  std::unique_ptr<int[]> viewpoint_of_; // cluster seen from here, -1
  std::unique_ptr<float[]> cost_;       // Dijkstra
  std::unique_ptr<int[]> parent_;
  std::vector<int> queue_;           // BFS scratch
  std::vector<std::vector<int>> buckets_;  // Dijkstra's queue (Dial), kept warm
  std::vector<FrontierCluster> clusters_;
  std::vector<Eigen::Vector2d> given_up_;
  std::optional<Eigen::Vector2d> last_goal_;
  std::optional<Eigen::Vector2d> last_pose_;
  double flown_ = 0.0;
  double reachable_area_ = 0.0;
  int reachable_frontier_cells_ = 0;
};

}  // namespace uavm
