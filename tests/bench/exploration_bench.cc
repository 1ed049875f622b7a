// exploration_bench.cc — The frontier explorer's cost per call (docs/performance.md,
// "Exploration"): mapping one 1440-beam scan, and one Plan, in a 20 x 12 m room mapped
// from eight places along its middle. A mission tick has a 5 ms CPU budget.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/planning/frontier_exploration.h"

namespace uavm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The room's walls, inside faces at x = 0, 20 and y = 0, 12: the range from p along a.
double RoomRange(const Eigen::Vector2d& p, double a) {
  const Eigen::Vector2d d(std::cos(a), std::sin(a));
  double r = std::numeric_limits<double>::infinity();
  if (d.x() > 1e-9) r = std::min(r, (20.0 - p.x()) / d.x());
  if (d.x() < -1e-9) r = std::min(r, -p.x() / d.x());
  if (d.y() > 1e-9) r = std::min(r, (12.0 - p.y()) / d.y());
  if (d.y() < -1e-9) r = std::min(r, -p.y() / d.y());
  return r;
}

PreparedScan Scan(const Eigen::Vector2d& p) {
  PreparedScan s;
  s.angle_min = -kPi;
  s.angle_increment = 2 * kPi / 1440;
  s.circular = true;
  for (int i = 0; i < 1440; ++i) {
    const double a = s.Bearing(i), r = RoomRange(p, a);
    s.ranges.push_back(r);
    s.points.push_back(r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return s;
}

void Mapped(FrontierExplorer* ex) {
  ex->Reset({2, 6});
  Pose pose;
  for (double x = 2; x < 18; x += 2) {
    pose.position = {x, 6, 1.5};
    ex->Update(Scan({x, 6}), pose);
  }
}

void BM_MapScan(benchmark::State& state) {
  FrontierExplorer ex;
  Mapped(&ex);
  const PreparedScan s = Scan({10, 6});
  Pose pose;
  pose.position = {10, 6, 1.5};
  for (auto _ : state) ex.grid().Integrate(s, pose);
}
BENCHMARK(BM_MapScan)->Unit(benchmark::kMicrosecond);

void BM_Plan(benchmark::State& state) {
  FrontierExplorer ex;
  Mapped(&ex);
  for (auto _ : state) benchmark::DoNotOptimize(ex.Plan({10, 6}));
}
BENCHMARK(BM_Plan)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavm

BENCHMARK_MAIN();
