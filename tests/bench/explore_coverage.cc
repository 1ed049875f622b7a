// explore_coverage.cc — How much of a building's reachable floor the inside exploration
// saw, from the simulator's truth (docs/performance.md, "Exploration").
//
//   uavm_explore_coverage WORLD [SEED] [key=value ...]   (mission parameters, e.g. explore=walls)
//
// Flies missions/enter_explore_exit.lua as `uavm sim` does. While the UAV is truly inside,
// every fifth tick 360 level rays are cast from its true pose, 8 m at most (the map's
// max_range): the floor cells they cross are "seen". Afterwards, at the median altitude
// flown inside: the free floor F is the free cells under a ceiling connected to the first
// inside position; the cells of F at least `clearance` (0.75 m) from every solid and
// connected to the entry are where the UAV's centre can go, and the reachable floor R is
// F within `clearance` of those. Printed: seen ∩ R over R (and seen ∩ F over F), one line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <string>
#include <vector>

#include "programs/sim_mission.h"

namespace {

using uavm::programs::SimMission;
using uavm::programs::SimMissionOptions;

constexpr double kRes = 0.1, kClearance = 0.75, kRange = 8.0;

struct Grid {
  double x0 = 0, y0 = 0;
  int nx = 0, ny = 0;
  int Index(double x, double y) const {
    const int i = static_cast<int>(std::floor((x - x0) / kRes)), j = static_cast<int>(std::floor((y - y0) / kRes));
    return i < 0 || j < 0 || i >= nx || j >= ny ? -1 : j * nx + i;
  }
  double X(int k) const { return x0 + (k % nx + 0.5) * kRes; }
  double Y(int k) const { return y0 + (k / nx + 0.5) * kRes; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s WORLD [SEED] [key=value ...]\n", argv[0]);
    return 2;
  }
  SimMissionOptions o;
  o.mission = std::string(UAVM_SOURCE_DIR) + "/missions/enter_explore_exit.lua";
  o.world = argv[1];
  o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
  if (argc > 2) o.seed = std::strtoul(argv[2], nullptr, 10);
  for (int a = 3; a < argc; ++a) {
    const std::string kv = argv[a];
    const auto eq = kv.find('=');
    if (eq != std::string::npos) o.params.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
  }
  SimMission sim(o);
  std::string error;
  if (!sim.Start(&error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  const uavm::sim::Scene& scene = sim.simulator().scene();
  Grid g;
  const auto& w = sim.world();
  g.x0 = std::max(w.bounds_min.x(), -60.0);
  g.y0 = std::max(w.bounds_min.y(), -60.0);
  g.nx = static_cast<int>((std::min(w.bounds_max.x(), 60.0) - g.x0) / kRes) + 1;
  g.ny = static_cast<int>((std::min(w.bounds_max.y(), 60.0) - g.y0) / kRes) + 1;
  std::vector<char> seen(static_cast<std::size_t>(g.nx) * g.ny, 0);
  std::vector<double> zs;
  Eigen::Vector3d entry = Eigen::Vector3d::Zero();
  int tick = 0;
  while (sim.Tick()) {
    if (++tick % 5 || !sim.simulator().TrulyInside()) continue;
    const uavm::Pose p = sim.simulator().TruePose();
    if (zs.empty()) entry = p.position;
    zs.push_back(p.position.z());
    for (int b = 0; b < 360; ++b) {
      const double a = b * M_PI / 180.0;
      const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
      uavm::sim::SceneHit hit;
      const double r = scene.Cast(p.position, d, kRange, &hit) ? hit.range : kRange;
      for (double t = 0; t < r; t += 0.5 * kRes) {
        const int k = g.Index(p.position.x() + t * d.x(), p.position.y() + t * d.y());
        if (k >= 0) seen[static_cast<std::size_t>(k)] = 1;
      }
    }
  }
  const uavm::programs::SimSummary s = sim.Summary();
  if (zs.empty()) {
    std::printf("%s seed %lu: never inside; success %d, %s\n", o.world.c_str(), o.seed, s.success, s.message.c_str());
    return 1;
  }
  std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
  const double z = zs[zs.size() / 2];
  // F: free cells under a ceiling, connected to the entry.
  const std::size_t n = seen.size();
  std::vector<float> clear(n, -1.0f);  // -1: not in F (or not visited)
  const Eigen::Vector3d half(0.01, 0.01, 0.01);
  auto free_inside = [&](int k) {
    const Eigen::Vector3d c(g.X(k), g.Y(k), z);
    const double d = scene.Clearance(c, half, 0.0, 1.5);
    if (d <= 0.02) return -1.0;
    uavm::sim::SceneHit up;
    if (!scene.Cast(c, Eigen::Vector3d::UnitZ(), 10.0, &up)) return -1.0;
    return d;
  };
  std::deque<int> q;
  const int e = g.Index(entry.x(), entry.y());
  std::vector<char> visited(n, 0);
  q.push_back(e);
  visited[static_cast<std::size_t>(e)] = 1;
  std::vector<int> floor;
  while (!q.empty()) {
    const int k = q.front();
    q.pop_front();
    const double d = free_inside(k);
    if (d < 0) continue;
    clear[static_cast<std::size_t>(k)] = static_cast<float>(d);
    floor.push_back(k);
    const int i = k % g.nx, j = k / g.nx;
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& o2 : nb) {
      const int a = i + o2[0], b = j + o2[1];
      if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
      const int m = b * g.nx + a;
      if (!visited[static_cast<std::size_t>(m)]) {
        visited[static_cast<std::size_t>(m)] = 1;
        q.push_back(m);
      }
    }
  }
  // C: where the centre can go (clearance), connected to the entry's nearest such cell.
  int c0 = -1;
  double best = 1e18;
  for (int k : floor)
    if (clear[static_cast<std::size_t>(k)] >= kClearance) {
      const double d = std::hypot(g.X(k) - entry.x(), g.Y(k) - entry.y());
      if (d < best) best = d, c0 = k;
    }
  std::vector<char> centre(n, 0);
  if (c0 >= 0) {
    q.push_back(c0);
    centre[static_cast<std::size_t>(c0)] = 1;
    while (!q.empty()) {
      const int k = q.front();
      q.pop_front();
      const int i = k % g.nx, j = k / g.nx;
      const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& o2 : nb) {
        const int a = i + o2[0], b = j + o2[1];
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
        const int m = b * g.nx + a;
        if (!centre[static_cast<std::size_t>(m)] && clear[static_cast<std::size_t>(m)] >= kClearance) {
          centre[static_cast<std::size_t>(m)] = 1;
          q.push_back(m);
        }
      }
    }
  }
  // R: F within kClearance of C.
  const int r = static_cast<int>(std::ceil(kClearance / kRes));
  int reach = 0, reach_seen = 0, floor_seen = 0;
  for (int k : floor) {
    floor_seen += seen[static_cast<std::size_t>(k)];
    const int i = k % g.nx, j = k / g.nx;
    bool in = false;
    for (int b = std::max(0, j - r); b <= std::min(g.ny - 1, j + r) && !in; ++b)
      for (int a = std::max(0, i - r); a <= std::min(g.nx - 1, i + r) && !in; ++a)
        in = centre[static_cast<std::size_t>(b * g.nx + a)] && (a - i) * (a - i) + (b - j) * (b - j) <= r * r;
    if (!in) continue;
    ++reach;
    reach_seen += seen[static_cast<std::size_t>(k)];
  }
  const double cell = kRes * kRes;
  std::printf("%s seed %lu: success %d collisions %d t %.0f s | floor %.1f m2, reachable %.1f m2, seen %.1f m2 of it "
              "= %.1f %% (floor seen %.1f %%) | %s\n",
              o.world.c_str(), o.seed, s.success, s.collisions, s.sim_time_s, floor.size() * cell, reach * cell,
              reach_seen * cell, reach ? 100.0 * reach_seen / reach : 0.0,
              floor.empty() ? 0.0 : 100.0 * floor_seen / floor.size(), s.message.c_str());
  return 0;
}
