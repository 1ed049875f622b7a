// frontier_exploration.cc — Frontier clusters, clearance and the Dijkstra search to the
// nearest reachable one.
#include "engine/planning/frontier_exploration.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace uavm {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kNone = -1;
constexpr int kIgnored = -2;  // cluster_of_: a frontier cell of a too small or given-up cluster
constexpr int kDx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// std::lround of a non-negative float below 2^23, without the library call (it was a
// tenth of a plan): v - floor(v) is exact there, so the halfway cases round up as lround's.
int RoundNonNegative(float v) {
  const int r = static_cast<int>(v);
  return v - static_cast<float>(r) >= 0.5f ? r + 1 : r;
}
}  // namespace

const char* ToString(ExplorationStatus s) {
  switch (s) {
    case ExplorationStatus::kGoal: return "goal";
    case ExplorationStatus::kExplored: return "explored: no reachable frontier left";
    case ExplorationStatus::kBudgetSpent: return "exploration budget spent";
    case ExplorationStatus::kNotInMap: return "the UAV is outside the mapped square";
    case ExplorationStatus::kBlocked: return "no traversable cell near the UAV";
  }
  return "?";
}

FrontierExplorer::FrontierExplorer(const OccupancyGridParams& grid, const FrontierParams& params)
    : grid_(grid), params_(params) {
  const std::size_t n = static_cast<std::size_t>(grid_.width()) * static_cast<std::size_t>(grid_.height());
  clearance_.reset(new float[n]);
  cluster_of_.reset(new int[n]);
  viewpoint_of_.reset(new int[n]);
  cost_.reset(new float[n]);
  parent_.reset(new int[n]);
  queue_.reserve(n);
}

std::size_t FrontierExplorer::MemoryBytes(const OccupancyGridParams& grid) {
  const std::size_t side = static_cast<std::size_t>(OccupancyGrid::Side(grid));
  // Log-odds, clearance, cluster, viewpoint, cost, parent and the BFS queue's reserve.
  const std::size_t per_cell = 3 * sizeof(float) + 3 * sizeof(int) + sizeof(int);
  return side * side * per_cell;
}

void FrontierExplorer::Reset(const Eigen::Vector2d& center) {
  grid_.Reset(center);
  clusters_.clear();
  given_up_.clear();
  last_goal_.reset();
  last_pose_.reset();
  flown_ = 0.0;
  reachable_area_ = 0.0;
  reachable_frontier_cells_ = 0;
}

void FrontierExplorer::Update(const PreparedScan& scan, const Pose& pose) {
  const Eigen::Vector2d p = pose.position.head<2>();
  if (last_pose_) flown_ += (p - *last_pose_).norm();
  last_pose_ = p;
  grid_.Integrate(scan, pose);
}

// A free cell with an unknown 4-neighbour and no occupied cell within two: beams grazing a
// thin wall clear some of its cells now and then, and the unknown behind it must not
// become a frontier each time (the UAV flew to and fro between the wings of an L).
bool FrontierExplorer::Frontier(int i) const {
  if (grid_.State(i) != CellState::kFree) return false;
  const Cell c = grid_.CellAt(i);
  bool unknown = false;
  for (int k = 0; k < 4 && !unknown; ++k) {
    const Cell n{c.x + kDx8[k], c.y + kDy8[k]};
    unknown = grid_.Contains(n) && grid_.State(grid_.Index(n)) == CellState::kUnknown;
  }
  if (!unknown) return false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const Cell n{c.x + dx, c.y + dy};
      if (grid_.Contains(n) && grid_.State(grid_.Index(n)) == CellState::kOccupied) return false;
    }
  return true;
}

bool FrontierExplorer::GivenUp(const Eigen::Vector2d& p) const {
  const double r = params_.give_up_radius + grid_.resolution();
  for (const Eigen::Vector2d& g : given_up_)
    if ((p - g).squaredNorm() <= r * r) return true;
  return false;
}

// Two-pass chamfer distance (1 and sqrt 2 per cell) from the occupied cells, over the
// touched box grown by the clamp: exact enough for a clearance of a few cells.
void FrontierExplorer::ComputeClearance() {
  const int n = grid_.width();
  const double res = grid_.resolution();
  const float cap = static_cast<float>(params_.preferred_clearance + res);
  const int grow = static_cast<int>(std::ceil(cap / res)) + 1;
  const int x0 = std::max(0, grid_.touched_min().x - grow), x1 = std::min(n - 1, grid_.touched_max().x + grow);
  const int y0 = std::max(0, grid_.touched_min().y - grow), y1 = std::min(n - 1, grid_.touched_max().y + grow);
  const float d1 = static_cast<float>(res), d2 = static_cast<float>(res * std::sqrt(2.0));
  auto at = [&](int x, int y) -> float& { return clearance_[static_cast<std::size_t>(y * n + x)]; };
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) at(x, y) = grid_.State(y * n + x) == CellState::kOccupied ? 0.0f : cap;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      float& d = at(x, y);
      if (x > x0) d = std::min(d, at(x - 1, y) + d1);
      if (y > y0) d = std::min(d, at(x, y - 1) + d1);
      if (x > x0 && y > y0) d = std::min(d, at(x - 1, y - 1) + d2);
      if (x < x1 && y > y0) d = std::min(d, at(x + 1, y - 1) + d2);
    }
  for (int y = y1; y >= y0; --y)
    for (int x = x1; x >= x0; --x) {
      float& d = at(x, y);
      if (x < x1) d = std::min(d, at(x + 1, y) + d1);
      if (y < y1) d = std::min(d, at(x, y + 1) + d1);
      if (x < x1 && y < y1) d = std::min(d, at(x + 1, y + 1) + d2);
      if (x > x0 && y < y1) d = std::min(d, at(x - 1, y + 1) + d2);
    }
}

// Frontier cells, 8-connected into clusters; small and given-up ones are ignored.
void FrontierExplorer::FindFrontiers() {
  clusters_.clear();
  const int n = grid_.width();
  const Cell lo = grid_.touched_min(), hi = grid_.touched_max();
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) cluster_of_[static_cast<std::size_t>(y * n + x)] = kNone;
  std::vector<int> members;
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      const int start = y * n + x;
      if (cluster_of_[static_cast<std::size_t>(start)] != kNone || !Frontier(start)) continue;
      const int id = static_cast<int>(clusters_.size());
      members.clear();
      queue_.clear();
      queue_.push_back(start);
      cluster_of_[static_cast<std::size_t>(start)] = id;
      for (std::size_t q = 0; q < queue_.size(); ++q) {
        const int i = queue_[q];
        members.push_back(i);
        const Cell c = grid_.CellAt(i);
        for (int k = 0; k < 8; ++k) {
          const Cell m{c.x + kDx8[k], c.y + kDy8[k]};
          if (!grid_.Contains(m)) continue;
          const int j = grid_.Index(m);
          if (!Frontier(j) || cluster_of_[static_cast<std::size_t>(j)] != kNone) continue;
          cluster_of_[static_cast<std::size_t>(j)] = id;
          queue_.push_back(j);
        }
      }
      FrontierCluster cl;
      int kept = 0;
      for (int i : members) {
        const Eigen::Vector2d p = grid_.Center(grid_.CellAt(i));
        if (GivenUp(p)) {
          cluster_of_[static_cast<std::size_t>(i)] = kIgnored;
          continue;
        }
        cl.centroid += p;
        ++kept;
      }
      if (kept < params_.min_cluster_cells) {
        for (int i : members) cluster_of_[static_cast<std::size_t>(i)] = kIgnored;
        continue;
      }
      cl.cells = kept;
      cl.centroid /= kept;
      clusters_.push_back(cl);
    }
}

// Cells from which a cluster is in view: free cells within view_radius of one of its
// cells, reached through free cells (so not through a wall).
void FrontierExplorer::MarkViewpoints() {
  const int n = grid_.width();
  const Cell lo = grid_.touched_min(), hi = grid_.touched_max();
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) viewpoint_of_[static_cast<std::size_t>(y * n + x)] = kNone;
  queue_.clear();
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      const int i = y * n + x;
      if (cluster_of_[static_cast<std::size_t>(i)] >= 0) {
        viewpoint_of_[static_cast<std::size_t>(i)] = cluster_of_[static_cast<std::size_t>(i)];
        parent_[static_cast<std::size_t>(i)] = i;  // source cell
        queue_.push_back(i);
      }
    }
  const int r2 = static_cast<int>(std::pow(params_.view_radius / grid_.resolution(), 2));
  for (std::size_t q = 0; q < queue_.size(); ++q) {
    const int i = queue_[q];
    const Cell c = grid_.CellAt(i);
    const Cell src = grid_.CellAt(parent_[static_cast<std::size_t>(i)]);
    for (int k = 0; k < 8; ++k) {
      const Cell m{c.x + kDx8[k], c.y + kDy8[k]};
      if (!grid_.Contains(m)) continue;
      const int j = grid_.Index(m);
      if (grid_.State(j) != CellState::kFree || viewpoint_of_[static_cast<std::size_t>(j)] != kNone) continue;
      if ((m.x - src.x) * (m.x - src.x) + (m.y - src.y) * (m.y - src.y) > r2) continue;
      viewpoint_of_[static_cast<std::size_t>(j)] = viewpoint_of_[static_cast<std::size_t>(i)];
      parent_[static_cast<std::size_t>(j)] = parent_[static_cast<std::size_t>(i)];
      queue_.push_back(j);
    }
  }
}

bool FrontierExplorer::StraightTraversable(const Cell& a, const Cell& b) const {
  const float need = std::min(static_cast<float>(params_.clearance), clearance_[static_cast<std::size_t>(grid_.Index(a))]);
  bool ok = true;
  TraceLine(a, b, [&](const Cell& c) {
    const int i = grid_.Index(c);
    ok = grid_.State(i) == CellState::kFree && clearance_[static_cast<std::size_t>(i)] >= need;
    return ok;
  });
  return ok;
}

// The path's cells (UAV first) as waypoints: each leg straight through traversable cells
// and at most waypoint_spacing long.
void FrontierExplorer::Shorten(const std::vector<int>& path, std::vector<Eigen::Vector2d>* out) const {
  out->clear();
  std::size_t at = 0;
  const double spacing = params_.waypoint_spacing;
  while (at + 1 < path.size()) {
    const Cell a = grid_.CellAt(path[at]);
    std::size_t best = at + 1;
    for (std::size_t j = at + 1; j < path.size(); ++j) {
      const Cell b = grid_.CellAt(path[j]);
      if ((grid_.Center(b) - grid_.Center(a)).norm() > spacing) break;
      if (StraightTraversable(a, b)) best = j;
    }
    out->push_back(grid_.Center(grid_.CellAt(path[best])));
    at = best;
  }
}

// Dijkstra from `start`. From a cell nearer a wall than `clearance` (just in through a
// window) the search may only climb away from the walls until it reaches traversable
// cells; from those on only traversable cells count. With a target, it ends at the first
// traversable cell within target_radius of it; without, at the nearest viewpoint of a
// frontier cluster (keeping the previous goal while it is not much farther).
FrontierExplorer::SearchResult FrontierExplorer::Search(const Cell& start, const Eigen::Vector2d* target,
                                                        double target_radius) {
  SearchResult r;
  const int n = grid_.width();
  const Cell lo = grid_.touched_min(), hi = grid_.touched_max();
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      cost_[static_cast<std::size_t>(y * n + x)] = kInf;
      parent_[static_cast<std::size_t>(y * n + x)] = kNone;
    }
  const int s = grid_.Index(start);
  // Dial's buckets: costs in whole centimetres, and a step costs at most
  // res * sqrt 2 * (1 + clearance_cost), so a ring of more buckets than that holds every
  // cost still queued. O(1) per push and pop: a tick's CPU budget is a few milliseconds.
  const float res = static_cast<float>(grid_.resolution());
  const float c_min = static_cast<float>(params_.clearance), c_pref = static_cast<float>(params_.preferred_clearance);
  const float span = std::max(1e-3f, c_pref - c_min);
  const int max_step = static_cast<int>(std::ceil(100.0 * grid_.resolution() * 1.41421356 * (1.0 + params_.clearance_cost))) + 1;
  if (static_cast<int>(buckets_.size()) < max_step + 1) buckets_.resize(static_cast<std::size_t>(max_step + 1));
  const int ring = static_cast<int>(buckets_.size());
  for (auto& b : buckets_) b.clear();
  cost_[static_cast<std::size_t>(s)] = 0.0f;
  buckets_[0].push_back(s);
  int queued = 1;
  const int last = last_goal_ ? grid_.Index(grid_.CellOf(*last_goal_)) : kNone;
  const double target_r2 = target_radius * target_radius;
  std::vector<char> cluster_reached(clusters_.size(), 0);
  float goal_cost = kInf;
  for (int d_cm = 0; queued > 0; ++d_cm) {
    std::vector<int>& bucket = buckets_[static_cast<std::size_t>(d_cm % ring)];
    for (std::size_t bi = 0; bi < bucket.size(); ++bi) {
      const int i = bucket[bi];
      --queued;
      const float d = static_cast<float>(d_cm);
      if (d > cost_[static_cast<std::size_t>(i)]) continue;  // queued again since, cheaper
      // Past the hysteresis window the goal is settled: stop.
      if (r.goal != kNone && (target || d > 1.5f * goal_cost + 100.0f)) {
        r.complete = false;
        queued = 0;
        break;
      }
      const bool trav = Traversable(i);
      ++r.reached;
      if (target) {
        if (trav && (grid_.Center(grid_.CellAt(i)) - *target).squaredNorm() <= target_r2) {
          r.goal = i;
          goal_cost = d;
        }
      } else if (const int vp = viewpoint_of_[static_cast<std::size_t>(i)]; trav && vp >= 0) {
        if (!cluster_reached[static_cast<std::size_t>(vp)]) {
          cluster_reached[static_cast<std::size_t>(vp)] = 1;
          r.reached_frontier += clusters_[static_cast<std::size_t>(vp)].cells;
        }
        if (r.goal == kNone) {
          r.goal = i;
          goal_cost = d;
        }
        // Keep the goal aimed at before while it is not much farther (no dithering
        // between two frontiers as the map grows).
        if (i == last && d <= 1.5f * goal_cost + 100.0f) r.goal = i;
      }
      const float ci = clearance_[static_cast<std::size_t>(i)];
      const Cell c = grid_.CellAt(i);
      for (int k = 0; k < 8; ++k) {
        const Cell m{c.x + kDx8[k], c.y + kDy8[k]};
        if (!grid_.Contains(m)) continue;
        const int j = grid_.Index(m);
        if (grid_.State(j) != CellState::kFree) continue;
        const float cj = clearance_[static_cast<std::size_t>(j)];
        if (!Traversable(j) && (trav || cj + 1e-4f < ci)) continue;
        const float step = (k < 4 ? res : res * 1.41421356f);
        const float penalty = 1.0f + static_cast<float>(params_.clearance_cost) * std::clamp((c_pref - cj) / span, 0.0f, 1.0f);
        const int nd = d_cm + std::max(1, RoundNonNegative(100.0f * step * penalty));
        if (static_cast<float>(nd) < cost_[static_cast<std::size_t>(j)]) {
          cost_[static_cast<std::size_t>(j)] = static_cast<float>(nd);
          parent_[static_cast<std::size_t>(j)] = i;
          buckets_[static_cast<std::size_t>(nd % ring)].push_back(j);
          ++queued;
        }
      }
    }
    bucket.clear();
  }
  return r;
}

void FrontierExplorer::PathTo(int goal, const Eigen::Vector2d& uav, ExplorationPlan* plan) const {
  std::vector<int> path;
  for (int i = goal; i != kNone; i = parent_[static_cast<std::size_t>(i)]) path.push_back(i);
  std::reverse(path.begin(), path.end());
  Shorten(path, &plan->waypoints);
  if (plan->waypoints.empty()) plan->waypoints.push_back(grid_.Center(grid_.CellAt(goal)));
  plan->status = ExplorationStatus::kGoal;
  Eigen::Vector2d prev = uav;
  for (const Eigen::Vector2d& w : plan->waypoints) {
    plan->path_length += (w - prev).norm();
    prev = w;
  }
}

bool FrontierExplorer::InTouchedBox(const Cell& c) const {
  return !grid_.empty() && grid_.Contains(c) && c.x >= grid_.touched_min().x && c.y >= grid_.touched_min().y &&
         c.x <= grid_.touched_max().x && c.y <= grid_.touched_max().y;
}

ExplorationPlan FrontierExplorer::Plan(const Eigen::Vector2d& uav) {
  ExplorationPlan plan;
  const Cell start = grid_.CellOf(uav);
  if (!InTouchedBox(start)) {
    plan.status = ExplorationStatus::kNotInMap;
    return plan;
  }
  if (last_goal_ && (uav - *last_goal_).norm() < params_.reach_radius) {
    given_up_.push_back(*last_goal_);  // what is still a frontier from here cannot be seen
    last_goal_.reset();
  }
  ComputeClearance();
  FindFrontiers();
  MarkViewpoints();
  const SearchResult r = Search(start, nullptr, 0.0);
  if (r.complete) {
    reachable_area_ = r.reached * grid_.resolution() * grid_.resolution();
    reachable_frontier_cells_ = r.reached_frontier;
  } else {  // not searched to the end: every live cluster counts as still to see
    reachable_area_ = grid_.FreeArea();
    reachable_frontier_cells_ = 0;
    for (const FrontierCluster& c : clusters_) reachable_frontier_cells_ += c.cells;
  }
  if (flown_ >= params_.budget_m) {
    plan.status = ExplorationStatus::kBudgetSpent;
    return plan;
  }
  if (r.goal == kNone) {
    plan.status = r.reached <= 1 && !Traversable(grid_.Index(start)) ? ExplorationStatus::kBlocked
                                                                      : ExplorationStatus::kExplored;
    return plan;
  }
  PathTo(r.goal, uav, &plan);
  plan.frontier = clusters_[static_cast<std::size_t>(viewpoint_of_[static_cast<std::size_t>(r.goal)])].centroid;
  last_goal_ = grid_.Center(grid_.CellAt(r.goal));
  return plan;
}

ExplorationPlan FrontierExplorer::PlanTo(const Eigen::Vector2d& uav, const Eigen::Vector2d& target, double radius) {
  ExplorationPlan plan;
  const Cell start = grid_.CellOf(uav);
  if (!InTouchedBox(start)) {
    plan.status = ExplorationStatus::kNotInMap;
    return plan;
  }
  ComputeClearance();
  const SearchResult r = Search(start, &target, radius);
  if (r.goal == kNone) {
    plan.status = ExplorationStatus::kBlocked;
    return plan;
  }
  PathTo(r.goal, uav, &plan);
  plan.frontier = target;
  return plan;
}

void FrontierExplorer::GiveUp(const Eigen::Vector2d& p) {
  given_up_.push_back(p);
  last_goal_.reset();
}

double FrontierExplorer::ExploredFraction() const {
  const double band = reachable_frontier_cells_ * grid_.resolution() * params_.view_radius;
  const double known = reachable_area_;
  return known + band > 0 ? known / (known + band) : 0.0;
}

}  // namespace uavm
