// world_generator_test.cc — Generated buildings load, are deterministic, and contain what
// their class names, measured on the loaded world's solids rather than taken from the
// generator's own metadata (which is checked against the measurement).
#include "drivers/sim/world_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>

#include <unistd.h>

#include "drivers/sim/world_loader.h"

namespace uavm::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Boxes stand upright (yaw only), so box-box tests are 2D separating axes plus z.
Eigen::Vector2d AxisX(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }
Eigen::Vector2d AxisY(double yaw) { return {-std::sin(yaw), std::cos(yaw)}; }

bool Overlap(const Box& a, const Box& b) {
  if (std::abs(a.center.z() - b.center.z()) >= 0.5 * (a.size.z() + b.size.z())) return false;
  const Eigen::Vector2d d = (b.center - a.center).head<2>();
  const Eigen::Vector2d axes[4] = {AxisX(a.yaw), AxisY(a.yaw), AxisX(b.yaw), AxisY(b.yaw)};
  for (const auto& ax : axes) {
    auto radius = [&](const Box& x) {
      return 0.5 * x.size.x() * std::abs(AxisX(x.yaw).dot(ax)) + 0.5 * x.size.y() * std::abs(AxisY(x.yaw).dot(ax));
    };
    if (std::abs(d.dot(ax)) >= radius(a) + radius(b)) return false;
  }
  return true;
}

// The parameters s in [0, s_max] where p + s * dir (horizontal) is inside the box, or an
// empty interval (lo > hi).
std::pair<double, double> LineInBox(const Box& b, const Eigen::Vector3d& p, const Eigen::Vector2d& dir, double s_max) {
  if (std::abs(p.z() - b.center.z()) >= 0.5 * b.size.z()) return {1, 0};
  double lo = 0, hi = s_max;
  const Eigen::Vector2d d = (p - b.center).head<2>();
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d ax = i == 0 ? AxisX(b.yaw) : AxisY(b.yaw);
    const double half = 0.5 * b.size[i], o = d.dot(ax), v = dir.dot(ax);
    if (std::abs(v) < 1e-12) {
      if (std::abs(o) >= half) return {1, 0};
      continue;
    }
    double t0 = (-half - o) / v, t1 = (half - o) / v;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return {lo, hi};
}

double HorizontalDistance(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = (p - b.center).head<2>();
  const double dx = std::max(0.0, std::abs(d.dot(AxisX(b.yaw))) - 0.5 * b.size.x());
  const double dy = std::max(0.0, std::abs(d.dot(AxisY(b.yaw))) - 0.5 * b.size.y());
  return std::hypot(dx, dy);
}

// A window as measured on the compiled world.
struct Measured {
  double corner = kInf;  // along the outer face to where it ends in air (a convex corner)
  double beside = kInf;  // along the outer face to the first solid standing out of it
  bool corridor_clear = false;
  bool outside_zone_clear = false, inside_zone_clear = false, aperture_clear = false;
};

// A box in a window's frame: along [a0, a1], normal [n0, n1] (n into the building, from
// the wall's middle), the window's height less 2 mm.
Box WindowBox(const WorldWindow& w, double wall_yaw, double a0, double a1, double n0, double n1, double shrink_z = 0.002) {
  Box b;
  const Eigen::Vector2d ax = AxisX(wall_yaw), n = AxisY(wall_yaw);
  const Eigen::Vector2d c = w.geometry.center.head<2>() + 0.5 * (a0 + a1) * ax + 0.5 * (n0 + n1) * n;
  b.center = {c.x(), c.y(), w.geometry.center.z()};
  b.size = {a1 - a0, n1 - n0, w.geometry.height - shrink_z};
  b.yaw = wall_yaw;
  return b;
}

Measured Measure(const World& world, const CompiledWorld& c, const WorldWindow& w, int outer_walls) {
  Measured m;
  const double yaw = world.walls[w.wall].box.yaw, t = w.thickness, hw = 0.5 * w.geometry.width;
  const Eigen::Vector2d ax = AxisX(yaw), n = AxisY(yaw);
  auto clear = [&](const Box& probe, const std::function<bool(int)>& ignore) {
    for (std::size_t i = 0; i < c.solids.size(); ++i)
      if (!ignore(static_cast<int>(i)) && Overlap(probe, c.solids[i])) return false;
    return true;
  };
  auto own = [&](int i) { return c.solid_wall[i] == w.wall; };
  auto outer = [&](int i) { return c.solid_wall[i] >= 0 && c.solid_wall[i] < outer_walls; };
  // Through the opening, 1.5 m before and behind it.
  m.corridor_clear = clear(WindowBox(w, yaw, -hw + 0.001, hw - 0.001, -0.5 * t - 1.5, 0.5 * t + 1.5), own);
  // Outside: 0.29 m either side along the face and 0.29 m out of it, nothing at all.
  m.outside_zone_clear = clear(WindowBox(w, yaw, -hw - 0.29, hw + 0.29, -0.5 * t - 0.29, -0.5 * t - 0.001), [](int) { return false; });
  // Inside: no interior wall or furniture within 0.29 m of the jambs and the inner face.
  m.inside_zone_clear = clear(WindowBox(w, yaw, -hw - 0.29, hw + 0.29, 0.5 * t + 0.001, 0.5 * t + 0.29), outer);
  // Through the wall, 4 cm wider than the opening: only its own wall (a side wall at a
  // convex corner keeps 5 cm away).
  m.aperture_clear = clear(WindowBox(w, yaw, -hw - 0.04, hw + 0.04, -0.5 * t + 0.001, 0.5 * t - 0.001), own);
  // Along the outer face from each jamb: 1 cm out of the face until the first solid, and
  // 1 cm into the wall until it ends (walls as whole boxes: the next window is no end).
  std::vector<Box> whole;
  for (const Wall& wall : world.walls) whole.push_back(wall.box);
  for (const auto* list : {&world.floors, &world.ceilings, &world.obstacles}) whole.insert(whole.end(), list->begin(), list->end());
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector2d dir = side * ax;
    const Eigen::Vector2d jamb = w.geometry.center.head<2>() + side * hw * ax;
    const Eigen::Vector3d out(jamb.x() - n.x() * (0.5 * t + 0.01), jamb.y() - n.y() * (0.5 * t + 0.01), w.geometry.center.z());
    const Eigen::Vector3d in(jamb.x() - n.x() * (0.5 * t - 0.01), jamb.y() - n.y() * (0.5 * t - 0.01), w.geometry.center.z());
    double beside = kInf;
    std::vector<std::pair<double, double>> covered;
    for (const Box& b : c.solids) {
      const auto o = LineInBox(b, out, dir, 4.0);
      if (o.first < o.second) beside = std::min(beside, o.first);
    }
    for (const Box& b : whole) {
      const auto i = LineInBox(b, in, dir, 4.0);
      if (i.first < i.second) covered.push_back(i);
    }
    std::sort(covered.begin(), covered.end());
    double at = 1e-4;
    for (const auto& iv : covered)
      if (iv.first <= at + 1e-9) at = std::max(at, iv.second);
    const double corner = at < 4.0 - 1e-9 && at < beside ? at : kInf;
    m.beside = std::min(m.beside, beside);
    m.corner = std::min(m.corner, corner);
  }
  return m;
}

TEST(WorldGenerator, ClassesAreKnownAndUnknownOnesRefused) {
  EXPECT_EQ(WorldClasses().back(), "mixed");
  EXPECT_TRUE(IsWorldClass("corner"));
  try {
    GenerateWorld(1, "cornr");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: simple"), std::string::npos) << e.what();
  }
}

TEST(WorldGenerator, SameSeedSameWorldOtherSeedOtherWorld) {
  EXPECT_EQ(GenerateWorld(7, "mixed").lua, GenerateWorld(7, "mixed").lua);
  EXPECT_NE(GenerateWorld(7, "mixed").lua, GenerateWorld(8, "mixed").lua);
  EXPECT_NE(GenerateWorld(7, "corner").lua, GenerateWorld(7, "annex").lua);
}

// Every world loads, and the class's feature, the layout's invariants and the metadata
// hold on the loaded world.
// With `path`, the Lua text is written there and read back by LoadWorldFile.
void CheckGeneratedWorld(std::uint64_t seed, const std::string& cls, const std::string& path = "") {
  {
    const std::string where = cls + " seed " + std::to_string(seed);
    SCOPED_TRACE(where);
    const GeneratedWorld g = GenerateWorld(seed, cls);
    ASSERT_EQ(g.lua, GenerateWorld(seed, cls).lua);
    World world;
    try {
      if (path.empty()) {
        world = LoadWorldString(g.lua, where);
      } else {
        std::ofstream(path) << g.lua;
        world = LoadWorldFile(path);
      }
    } catch (const WorldError& e) {
      FAIL() << e.what();
    }
    ASSERT_EQ(world.walls.size(), g.world.walls.size());
    const CompiledWorld c = Compile(world);
    ASSERT_EQ(c.windows.size(), g.windows.size());
    const int outer = g.features.outer_walls;

    int open = 0, flyable = 0, corner_flyable = 0, beside_flyable = 0, blocked_looking_flyable = 0, divided = 0;
    bool upper_flyable = false;
    double lowest_slab = kInf;
    for (const Box& f : world.floors) lowest_slab = std::min(lowest_slab, f.center.z() + 0.5 * f.size.z());
    for (std::size_t i = 0; i < c.windows.size(); ++i) {
      const WorldWindow& w = c.windows[i];
      const GeneratedWindow& meta = g.windows[i];
      SCOPED_TRACE(w.name);
      EXPECT_EQ(w.name, meta.name);
      EXPECT_EQ(w.state, meta.state);
      EXPECT_LT(w.wall, outer);
      EXPECT_LT((w.geometry.center - meta.center).norm(), 1e-6);
      const Measured m = Measure(world, c, w, outer);
      EXPECT_TRUE(m.aperture_clear) << "the opening cuts into another solid";
      EXPECT_TRUE(m.outside_zone_clear) << "structure within 0.3 m outside";
      EXPECT_TRUE(m.inside_zone_clear) << "an interior wall or furniture within 0.3 m inside";
      EXPECT_GE(m.beside, 0.3 - 1e-3);
      EXPECT_GE(m.corner, 0.3 - 1e-3);
      // The metadata's distances agree with the measurement where they matter.
      for (const auto& [meta_d, measured_d] : {std::pair<double, double>{meta.corner_distance, m.corner}, {meta.beside_distance, m.beside}})
        if (meta_d < 1.0 || measured_d < 1.0) { EXPECT_NEAR(meta_d, measured_d, 2e-3); }
      const bool is_open = w.state == OpeningState::kOpen;
      const bool big = w.geometry.width >= kFlyableWidth - 1e-9 && w.geometry.height >= kFlyableHeight - 1e-9;
      const bool fly = is_open && big && m.corridor_clear;
      EXPECT_EQ(fly, meta.flyable);
      open += is_open;
      flyable += fly;
      corner_flyable += fly && m.corner <= kCornerWindowDistance + 1e-6;
      beside_flyable += fly && m.beside <= kBesideWindowDistance + 1e-6;
      blocked_looking_flyable += is_open && big && !m.corridor_clear;
      upper_flyable = upper_flyable || (fly && w.geometry.center.z() > lowest_slab);
      // Piers: 0.3 m between openings of a wall whose heights overlap, but for the
      // mullion between a divided window's sashes (< 0.2 m, both sashes, both < 1.3 m).
      for (std::size_t k = i + 1; k < c.windows.size(); ++k) {
        const WorldWindow& o = c.windows[k];
        if (o.wall != w.wall) continue;
        if (std::abs(o.geometry.center.z() - w.geometry.center.z()) >= 0.5 * (o.geometry.height + w.geometry.height)) continue;
        const double gap = (o.geometry.center - w.geometry.center).head<2>().norm() - 0.5 * (o.geometry.width + w.geometry.width);
        if (gap < 0.2) {
          EXPECT_TRUE(meta.divided && g.windows[k].divided) << "gap " << gap << " to " << o.name;
          EXPECT_LT(w.geometry.width, kFlyableWidth);
          EXPECT_LT(o.geometry.width, kFlyableWidth);
          divided += is_open && o.state == OpeningState::kOpen;
        } else {
          EXPECT_GE(gap, 0.3 - 1e-3) << "pier to " << o.name;
        }
      }
    }
    EXPECT_EQ(open, g.features.open);
    EXPECT_EQ(flyable, g.features.flyable);
    EXPECT_EQ(corner_flyable, g.features.corner_flyable);
    EXPECT_EQ(beside_flyable, g.features.beside_flyable);

    // The start: outside (nothing above it), 3 m from every solid, inside the geofence.
    const Eigen::Vector3d& s = world.start.position;
    for (const Box& b : c.solids) {
      EXPECT_GE(HorizontalDistance(b, s), 3.0 - 1e-3);
    }
    EXPECT_TRUE((s.head<2>().array() > world.bounds_min.head<2>().array() + 3.0).all() &&
                (s.head<2>().array() < world.bounds_max.head<2>().array() - 3.0).all() && s.z() < world.bounds_max.z());
    for (const SmokeVolume& v : world.smoke) EXPECT_GE(HorizontalDistance(v.box, s), 1.0 - 1e-3);
    EXPECT_GE(s.z(), 0.8 - 1e-9);

    // What the class promises.
    if (cls == "no_open") {
      EXPECT_EQ(open, 0);
    } else {
      EXPECT_GE(flyable, 1) << "no flyable open window";
    }
    if (cls == "simple") {
      EXPECT_TRUE(world.floors.empty() && world.obstacles.empty() && world.smoke.empty());
      EXPECT_EQ(static_cast<int>(world.walls.size()), 4);
    }
    if (cls == "corner") { EXPECT_GE(corner_flyable, 1); }
    if (cls == "annex") { EXPECT_GE(beside_flyable, 1); }
    if (cls == "l_shape") { EXPECT_EQ(g.features.footprint, "l_shape"); }
    if (cls == "u_shape") { EXPECT_EQ(g.features.footprint, "u_shape"); }
    if (cls == "l_shape" || cls == "u_shape") { EXPECT_GE(outer, cls == "l_shape" ? 6 : 8); }
    if (cls == "multi_floor") { EXPECT_TRUE(upper_flyable); }
    if (cls == "interior") {
      EXPECT_GT(static_cast<int>(world.walls.size()), outer);
      EXPECT_GE(g.features.doorways, 1);
    }
    if (cls == "obstacle_behind") { EXPECT_GE(blocked_looking_flyable, 1); }
    if (cls == "divided") { EXPECT_GE(divided, 1); }
    if (cls == "smoke") { EXPECT_FALSE(world.smoke.empty()); }
    if (cls == "windy") { EXPECT_TRUE(world.wind.has_value() && world.localisation.has_value()); }
  }
}

// Seeds 1-1000, the classes in turn (76-77 seeds each; ~0.4 s).
TEST(WorldGenerator, ThousandSeedsLoadAndKeepTheirPromises) {
  const auto& classes = WorldClasses();
  for (std::uint64_t seed = 1; seed <= 1000 && !HasFailure(); ++seed) CheckGeneratedWorld(seed, classes[seed % classes.size()]);
}

// Issue 13's must-show: seeds 1-1000 of every class, each written out as its Lua text and
// read back by LoadWorldFile (what `uavm sim --world FILE` does), load and keep their
// class's promise (CheckGeneratedWorld: a flyable open window unless no_open, the class's
// feature measured on the loaded solids). 13 000 worlds: 6.7 s of CPU (49 s wall, niced,
// on the shared 2-core machine at load 13).
TEST(WorldGenerator, EveryClassThousandSeeds) {
  const std::string dir = ::testing::TempDir() + "uavm_worldgen_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/world.lua";
  int checked = 0;
  for (const std::string& cls : WorldClasses())
    for (std::uint64_t seed = 1; seed <= 1000 && !HasFailure(); ++seed, ++checked)
      CheckGeneratedWorld(seed, cls, path);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(checked, 1000 * static_cast<int>(WorldClasses().size()));
}

// The class statistics in docs/worlds.md are what `uavm worldgen --stats --seeds 1-1000`
// prints now (the same FormatWorldClassStatistics over every class, every world loaded;
// ~3-10 s). A generator change that moves a figure fails here; rewrite the tables with
//   UAVM_UPDATE_DOCS=1 build/bin/uavm_sim_tests --gtest_filter='*ClassStatisticsInDocs*'
// and review the diff.
TEST(WorldGenerator, ClassStatisticsInDocsAreCurrent) {
  std::vector<WorldClassStatistics> stats;
  for (const std::string& cls : WorldClasses()) {
    stats.push_back(ComputeWorldClassStatistics(cls, 1, 1000, true));
    EXPECT_EQ(stats.back().load_failures, 0) << cls << ": " << stats.back().first_failure;
    EXPECT_EQ(stats.back().worlds, 1000) << cls;
  }
  const std::string tables = FormatWorldClassStatistics(stats);
  const std::string path = std::string(UAVM_SOURCE_DIR) + "/docs/worlds.md";
  std::string doc;
  {
    std::ifstream f(path);
    ASSERT_TRUE(f) << path;
    doc.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  const std::string begin = "<!-- uavm worldgen --stats --seeds 1-1000: begin -->\n";
  const std::string end = "<!-- uavm worldgen --stats --seeds 1-1000: end -->";
  const std::size_t b = doc.find(begin), e = doc.find(end);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos && b < e) << path << " has no markers " << begin;
  const std::string documented = doc.substr(b + begin.size(), e - b - begin.size());
  const std::string want = "\n" + tables + "\n";
  if (std::getenv("UAVM_UPDATE_DOCS")) {
    std::ofstream(path) << doc.substr(0, b + begin.size()) << want << doc.substr(e);
    return;
  }
  EXPECT_EQ(documented, want) << "docs/worlds.md's class statistics are not the generator's; regenerate with "
                                 "UAVM_UPDATE_DOCS=1 build/bin/uavm_sim_tests --gtest_filter='*ClassStatisticsInDocs*'";
}

TEST(WorldGenerator, StatisticsCountWhatTheClassPromises) {
  const WorldClassStatistics s = ComputeWorldClassStatistics("corner", 1, 20, true);
  EXPECT_EQ(s.worlds, 20);
  EXPECT_EQ(s.load_failures, 0);
  EXPECT_EQ(s.with_corner_flyable, 20);
  EXPECT_NE(FormatWorldClassStatistics({s}).find("| corner | 20 | 0 |"), std::string::npos) << FormatWorldClassStatistics({s});
}

TEST(WorldGenerator, WorldToLuaRoundTrips) {
  const GeneratedWorld g = GenerateWorld(3, "windy");
  const World w = LoadWorldString(g.lua, "windy.lua");
  EXPECT_EQ(WorldToLua(w), WorldToLua(g.world));
  ASSERT_TRUE(w.wind && w.localisation);
  EXPECT_EQ(w.wind->mean, g.world.wind->mean);
  EXPECT_EQ(w.localisation->sigma_yaw, g.world.localisation->sigma_yaw);
  EXPECT_NE(GeneratedWorldJson(g).find("\"class\":\"windy\""), std::string::npos);
}

}  // namespace
}  // namespace uavm::sim
