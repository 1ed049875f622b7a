// world_generator.cc — Procedural buildings: a plan per class, then footprint, structure
// against the facades, rooms, windows, furniture, smoke, conditions and a start, laid out
// in the building's own frame (axis-aligned) and turned into a World at a random heading.
//
// Validity is by construction: every opening is placed inside an along-facade range that
// keeps it clear of the facade's ends (a convex corner's side wall, an inner corner's
// perpendicular wall), of the annexes and pillars standing out of it and of the interior
// walls meeting it, and 0.3 m of pier from its neighbours; furniture keeps out of the
// zones behind windows and doorways; the start is sampled outside, clear of everything.
// A placement that does not fit (a corner window on a facade too short) makes the whole
// attempt start again from the same stream, so a seed still names one world.
#include "drivers/sim/world_generator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "drivers/sim/world_loader.h"

namespace uavm::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Distances every layout keeps [m].
constexpr double kPierMin = 0.3;        // wall between two openings, and from structure
constexpr double kRoomMin = 3.0;        // clear width of a room a split leaves
constexpr double kWindowZoneDepth = 2.0;  // no furniture this far behind a window
constexpr double kStartClearMin = 3.0;  // start to any solid
constexpr double kStartClearMax = 12.0;
constexpr double kBoundsMargin = 18.0;  // building to geofence

// SplitMix64 (Steele, Lea and Flood, 2014): its output, and so a seed's world, is the same
// on every platform and standard library (std::uniform_real_distribution's is not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double a, double b) { return b <= a ? a : a + (b - a) * Uniform(); }
  int Int(int lo, int hi) { return lo + static_cast<int>(Next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool Chance(double p) { return Uniform() < p; }

 private:
  std::uint64_t state_;
};

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

using V2 = Eigen::Vector2d;

// Axis-aligned in the building's frame.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double Width() const { return x1 - x0; }
  double Depth() const { return y1 - y0; }
  Rect Grown(double m) const { return {x0 - m, y0 - m, x1 + m, y1 + m}; }
  bool Overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool Contains(const V2& p) const { return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1; }
  bool Contains(const Rect& o) const { return o.x0 >= x0 - 1e-9 && o.x1 <= x1 + 1e-9 && o.y0 >= y0 - 1e-9 && o.y1 <= y1 + 1e-9; }
  double Distance(const V2& p) const {
    const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1}), dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
    return std::hypot(dx, dy);
  }
  V2 Nearest(const V2& p) const { return {std::clamp(p.x(), x0, x1), std::clamp(p.y(), y0, y1)}; }
};

Rect RectOf(const V2& a, const V2& b) {
  return {std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()), std::max(a.y(), b.y())};
}

struct Interval {
  double a, b;
};

// [lo, hi] minus the blocked intervals: the free pieces, in order.
std::vector<Interval> Subtract(double lo, double hi, std::vector<Interval> blocked) {
  std::sort(blocked.begin(), blocked.end(), [](const Interval& p, const Interval& q) { return p.a < q.a; });
  std::vector<Interval> out;
  double at = lo;
  for (const Interval& b : blocked) {
    if (b.b <= at) continue;
    if (b.a >= hi) break;
    if (b.a > at) out.push_back({at, b.a});
    at = std::max(at, b.b);
  }
  if (at < hi) out.push_back({at, hi});
  return out;
}

// What stands out of a facade: along its outer face.
struct Structure {
  double a0, a1;
  std::string kind;  // "annex" or "pillar"
  double top;        // [m] its height
};

enum class Role { kRegular, kCorner, kBeside, kDivided, kProper, kBlocked };

struct Planned {
  double a0 = 0, a1 = 0;   // along the outer face from the facade's start corner
  int floor = 0;
  double bottom = 0, height = 0;  // sill altitude and height [m]
  bool type_a = false;
  Role role = Role::kRegular;
  int pair = -1;           // the other sash of a divided window (index in the facade)
  OpeningState state = OpeningState::kCovered;
  bool smoke_behind = false;
  std::string name;
};

// An outer wall along one edge of a block's footprint, its outer face from p0 along dir,
// n pointing into the block.
struct Facade {
  int block = 0;  // 0: the main building; 1...: annexes
  V2 p0, dir, n;
  double length = 0, t = 0, height = 0;
  bool convex0 = true, convex1 = true;  // the corners at its start and end
  std::vector<Structure> structures;
  std::vector<Interval> hard;  // where no opening may be (interior walls meeting it)
  std::vector<Planned> openings;

  V2 At(double a, double inward) const { return p0 + dir * a + n * inward; }
  Rect Band(double a0, double a1, double in0, double in1) const { return RectOf(At(a0, in0), At(a1, in1)); }
  // The range any opening must keep inside: clear of a convex corner's side wall (which
  // fills the last t of the face) by 0.05 m and 0.3 m at least, of an inner corner's
  // perpendicular wall by 0.3 m.
  double Lo() const { return convex0 ? std::max(kPierMin, t + 0.05) : kPierMin; }
  double Hi() const { return length - (convex1 ? std::max(kPierMin, t + 0.05) : kPierMin); }
  double Along(const V2& p) const { return (p - p0).dot(dir); }
  double Yaw() const { return std::atan2(dir.y(), dir.x()); }
};

struct WindowType {
  double width, height, sill;  // sill above the floor [m]
};

// A doorway's footprint, and the interior walls as boxes in the building's frame.
struct LocalBox {
  Eigen::Vector3d center, size;
  double yaw = 0;  // in the building's frame
  Surface surface = Surface::kWhite;
};

struct Room {
  std::vector<Rect> rects;  // the clear floor, a union of rectangles
  bool closed = true;       // bounded by walls on every side (splittable)
  bool Contains(const V2& p) const {
    for (const Rect& r : rects)
      if (r.Contains(p)) return true;
    return false;
  }
};

// What a class draws: the structure of the building and the hard parts it must contain.
struct Plan {
  std::string world_class;
  std::string footprint = "rectangle";
  int floors = 1;
  double t = 0.2;              // [m] outer walls
  int annexes = 0, pillars = 0;
  int splits = 0;              // interior walls dividing rooms
  double p_junction_closed = 0.5;  // an L's or U's wings walled off with a doorway
  int furniture_max = 0;       // per floor
  int columns_max = 0;         // per floor
  bool corner = false, beside = false, divided = false, obstacle_behind = false;
  bool beside_structure_only = false;  // beside an annex or pillar, not an inner corner
  bool smoke_inside = false, smoke_outside = false;
  bool open_upper = false;     // the flyable open window on an upper floor
  bool featured_only = false;  // no window open but the class's own
  bool no_open = false;
  int feature_floor = 0;       // -1: any floor
  double p_open = 0.12;        // for the other windows
  double p_special_open = 1.0;
  bool type_b = false;         // a second window type on some facades
  bool sun = false, wind = false, localisation = false;
  double regular_margin = 1.0; // [m] ordinary windows from facade ends and structures
  double p_blank = 0.1;        // a facade without windows
  bool small = false;          // a smaller footprint
  bool needs_doorway = false;  // at least two rooms and a doorway between them
};

const std::vector<std::string> kClasses = {"simple",   "corner",          "annex",   "l_shape", "u_shape",
                                           "multi_floor", "interior",     "obstacle_behind", "divided",
                                           "smoke",    "windy",           "no_open", "mixed"};

std::string PickFootprint(Rng& rng, double p_rect, double p_l) {
  const double u = rng.Uniform();
  return u < p_rect ? "rectangle" : u < p_rect + p_l ? "l_shape" : "u_shape";
}

Plan MakePlan(const std::string& cls, Rng& rng) {
  Plan p;
  p.world_class = cls;
  p.sun = rng.Chance(0.5);
  p.t = rng.Uniform(0.1, 0.5);
  p.type_b = rng.Chance(0.5);
  p.regular_margin = rng.Uniform(0.8, 2.0);
  if (cls == "simple") {
    p.small = true;
    p.type_b = false;
    p.p_blank = 0.0;
  } else if (cls == "corner") {
    p.footprint = PickFootprint(rng, 0.7, 0.3);
    p.floors = rng.Int(1, 2);
    p.t = rng.Uniform(0.1, 0.4);  // a corner window needs t + 0.05 <= 0.5 of pier
    p.corner = true;
    p.featured_only = true;
  } else if (cls == "annex") {
    p.floors = rng.Int(1, 2);
    if (rng.Chance(0.5)) p.annexes = 1; else p.pillars = rng.Int(1, 2);
    p.beside = true;
    p.beside_structure_only = true;
    p.featured_only = true;
  } else if (cls == "l_shape") {
    p.footprint = "l_shape";
    p.floors = rng.Int(1, 2);
  } else if (cls == "u_shape") {
    p.footprint = "u_shape";
    p.floors = rng.Int(1, 2);
  } else if (cls == "multi_floor") {
    p.footprint = PickFootprint(rng, 0.6, 0.2);
    p.floors = rng.Int(2, 3);
    p.open_upper = true;
    p.featured_only = true;
  } else if (cls == "interior") {
    p.footprint = PickFootprint(rng, 0.6, 0.4);
    p.floors = rng.Int(1, 2);
    p.splits = rng.Int(1, 3);
    p.p_junction_closed = 0.7;
    p.needs_doorway = true;
    p.furniture_max = 5;
    p.columns_max = 2;
  } else if (cls == "obstacle_behind") {
    p.floors = rng.Int(1, 2);
    p.obstacle_behind = true;
    p.featured_only = true;
  } else if (cls == "divided") {
    p.floors = rng.Int(1, 2);
    p.divided = true;
    p.featured_only = true;
  } else if (cls == "smoke") {
    p.footprint = PickFootprint(rng, 0.7, 0.3);
    p.floors = rng.Int(1, 2);
    const double u = rng.Uniform();
    p.smoke_inside = u < 0.65;
    p.smoke_outside = u >= 0.5;
    p.featured_only = true;
  } else if (cls == "windy") {
    p.floors = rng.Int(1, 2);
    p.wind = p.localisation = true;
  } else if (cls == "no_open") {
    p.footprint = PickFootprint(rng, 0.5, 0.25);
    p.floors = rng.Int(1, 3);
    p.no_open = true;
    if (rng.Chance(0.3)) p.splits = rng.Int(1, 2);
  } else if (cls == "mixed") {
    p.footprint = PickFootprint(rng, 0.5, 0.25);
    const double f = rng.Uniform();
    p.floors = f < 0.4 ? 1 : f < 0.75 ? 2 : 3;
    if (rng.Chance(0.25)) p.annexes = 1;
    if (rng.Chance(0.25)) p.pillars = rng.Int(1, 2);
    p.corner = rng.Chance(0.3);
    p.beside = rng.Chance(0.3) && (p.annexes || p.pillars || p.footprint != "rectangle");
    p.divided = rng.Chance(0.15);
    p.obstacle_behind = rng.Chance(0.15);
    if (p.corner) p.t = rng.Uniform(0.1, 0.4);
    if (rng.Chance(0.5)) p.splits = rng.Int(1, 3);
    if (rng.Chance(0.6)) p.furniture_max = 4;
    if (rng.Chance(0.3)) p.columns_max = 2;
    p.smoke_inside = rng.Chance(0.15);
    p.smoke_outside = rng.Chance(0.1);
    p.wind = rng.Chance(0.25);
    p.localisation = rng.Chance(0.25);
    p.feature_floor = -1;
    p.p_special_open = 0.5;
  }
  return p;
}

// One attempt at a building; Build() returns false when a placement the plan asks for
// does not fit, and the caller starts again.
class Builder {
 public:
  Builder(Rng& rng, const Plan& plan) : rng_(rng), plan_(plan) {}

  bool Build();
  GeneratedWorld Finish(std::uint64_t seed, const std::string& requested);

 private:
  // --- layout steps, in order
  void Footprint();
  void Facades(const std::vector<V2>& polygon, int block, double height);
  bool Annex();
  bool Pillar();
  void Interior();
  void InteriorHardIntervals();
  bool SpecialWindows();
  void RegularWindows();
  bool States();
  bool Furniture();
  bool Smoke();
  bool Start();

  // --- helpers
  double FloorZ(int k) const { return k * floor_height_; }
  double Clear() const { return floor_height_ - slab_; }  // clear height of a floor
  bool Free(const Facade& f, double a0, double a1, int floor, double pier = kPierMin) const;
  // Clear of the facade's ends and structures by the plan's margin, as ordinary windows:
  // a window that is not about a corner or structure is not near one.
  bool AwayFromEnds(const Facade& f, double a0, double a1) const {
    const double m = plan_.regular_margin;
    if (a0 < m || a1 > f.length - m) return false;
    for (const Structure& s : f.structures)
      if (a0 < s.a1 + m && s.a0 - m < a1) return false;
    return true;
  }
  int AddOpening(Facade& f, double a0, double a1, int floor, const WindowType& type, bool type_a, Role role);
  int FloorFor() { return plan_.feature_floor >= 0 ? plan_.feature_floor : rng_.Int(0, plan_.floors - 1); }
  V2 Behind(const Facade& f, const Planned& o, double depth) const {
    return f.At(0.5 * (o.a0 + o.a1), f.t + depth);
  }
  int RoomAt(const V2& p) const {
    for (std::size_t i = 0; i < rooms_.size(); ++i)
      if (rooms_[i].Contains(p)) return static_cast<int>(i);
    return -1;
  }
  bool Flyable(const Planned& o) const {
    return o.state == OpeningState::kOpen && o.a1 - o.a0 >= kFlyableWidth - 1e-9 && o.height >= kFlyableHeight - 1e-9 &&
           o.role != Role::kDivided && o.role != Role::kBlocked;
  }
  std::vector<Planned*> AllOpenings() {
    std::vector<Planned*> out;
    for (Facade& f : facades_)
      for (Planned& o : f.openings) out.push_back(&o);
    return out;
  }

  Rng& rng_;
  Plan plan_;
  double floor_height_ = 3.0, slab_ = 0.2, height_ = 3.0;
  double inner_t_ = 0.15;
  std::vector<Rect> parts_;  // the main footprint (outer faces), a union of rectangles
  std::vector<Room> rooms_;
  std::vector<Rect> annex_rects_;
  std::vector<double> annex_heights_;
  std::vector<Rect> pillar_rects_;
  std::vector<Facade> facades_;
  std::vector<LocalBox> inner_walls_;  // pieces, per floor
  std::vector<Rect> inner_wall_rects_;  // whole walls, for the facades' hard intervals
  std::vector<Rect> door_rects_;
  int splits_done_ = 0;
  WindowType type_a_{}, type_b_{};
  std::vector<LocalBox> obstacles_;
  int furniture_ = 0, columns_ = 0;
  std::vector<std::pair<LocalBox, double>> smoke_;
  bool smoke_inside_ = false, smoke_outside_ = false;
  std::vector<Rect> smoke_outside_rects_;
  V2 start_;
  double start_z_ = 1.0, start_yaw_ = 0.0, start_distance_ = 0.0;
  bool start_facing_ = false;
  struct Featured {
    int facade = -1, opening = -1;
  } featured_;
};

void Builder::Footprint() {
  floor_height_ = rng_.Uniform(2.5, 4.0);
  slab_ = rng_.Uniform(0.15, 0.3);
  height_ = plan_.floors * floor_height_;
  inner_t_ = rng_.Uniform(0.1, 0.25);
  std::vector<V2> poly;
  const std::string& shape = plan_.footprint;
  const double t = plan_.t;
  // The clear floor of each wing; where wings meet, the line is the inner face of the
  // wall at the inner corner, so a junction wall (on the far wing's side) closes it.
  std::vector<Rect> clear;
  std::vector<Rect> junctions;  // closed junction walls, before doorways
  if (shape == "rectangle") {
    const double w = plan_.small ? rng_.Uniform(5, 14) : rng_.Uniform(5, 20);
    const double d = plan_.small ? rng_.Uniform(4.5, 10) : rng_.Uniform(4.5, 14);
    poly = {{0, 0}, {w, 0}, {w, d}, {0, d}};
    parts_ = {{0, 0, w, d}};
    rooms_.push_back({{{t, t, w - t, d - t}}, true});
  } else if (shape == "l_shape") {
    const double w = rng_.Uniform(9, 22), d = rng_.Uniform(8, 18);
    const double wn = std::clamp(rng_.Uniform(0.35, 0.65) * w, 3.0, w - 4.0);
    const double dn = std::clamp(rng_.Uniform(0.35, 0.65) * d, 3.0, d - 4.0);
    const double dy = d - dn, wb = w - wn;
    poly = {{0, 0}, {w, 0}, {w, dy}, {wb, dy}, {wb, d}, {0, d}};
    parts_ = {{0, 0, w, dy}, {0, dy, wb, d}};
    const Rect a{t, t, w - t, dy - t};
    if (rng_.Chance(plan_.p_junction_closed)) {
      rooms_.push_back({{a}, true});
      rooms_.push_back({{{t, dy - t + inner_t_, wb - t, d - t}}, true});
      junctions.push_back({t - 0.05, dy - t, wb - t + 0.05, dy - t + inner_t_});
    } else {
      rooms_.push_back({{a, {t, dy - t, wb - t, d - t}}, false});
    }
  } else {
    const double w = rng_.Uniform(12, 26), d = rng_.Uniform(8, 16);
    const double wn = rng_.Uniform(4.5, w - 8.0);
    const double a = rng_.Uniform(4.0, w - wn - 4.0);
    const double dn = std::clamp(rng_.Uniform(0.4, 0.7) * d, 3.0, d - 4.0);
    const double dy = d - dn, b = a + wn;
    poly = {{0, 0}, {w, 0}, {w, d}, {b, d}, {b, dy}, {a, dy}, {a, d}, {0, d}};
    parts_ = {{0, 0, w, dy}, {0, dy, a, d}, {b, dy, w, d}};
    const Rect base{t, t, w - t, dy - t};
    rooms_.push_back({{base}, true});
    for (const auto& arm : {std::pair<double, double>{t, a - t}, std::pair<double, double>{b + t, w - t}}) {
      if (rng_.Chance(plan_.p_junction_closed)) {
        rooms_.push_back({{{arm.first, dy - t + inner_t_, arm.second, d - t}}, true});
        junctions.push_back({arm.first - 0.05, dy - t, arm.second + 0.05, dy - t + inner_t_});
      } else {
        rooms_[0].rects.push_back({arm.first, dy - t, arm.second, d - t});
        rooms_[0].closed = false;
      }
    }
  }
  Facades(poly, 0, height_);
  // Junction walls with a doorway each.
  for (const Rect& j : junctions) {
    const double len = j.Width() - 0.1;
    const double wd = rng_.Uniform(0.9, std::min(1.6, len - 0.6));
    const double d0 = j.x0 + 0.05 + rng_.Uniform(0.3, len - 0.3 - wd);
    inner_wall_rects_.push_back(j);
    const Rect door{d0, j.y0, d0 + wd, j.y1};
    door_rects_.push_back(door);
    for (int k = 0; k < plan_.floors; ++k) {
      const double z0 = FloorZ(k), z1 = FloorZ(k) + Clear() + 0.01;
      const double hd = std::min(rng_.Uniform(2.0, 2.3), Clear() - 0.1);
      for (const Rect& piece : {Rect{j.x0, j.y0, d0, j.y1}, Rect{d0 + wd, j.y0, j.x1, j.y1}})
        inner_walls_.push_back({{0.5 * (piece.x0 + piece.x1), 0.5 * (piece.y0 + piece.y1), 0.5 * (z0 + z1)},
                                {piece.Width(), piece.Depth(), z1 - z0}, 0.0, Surface::kWhite});
      inner_walls_.push_back({{0.5 * (door.x0 + door.x1), 0.5 * (door.y0 + door.y1), 0.5 * (z0 + hd + z1)},
                              {door.Width(), door.Depth(), z1 - z0 - hd}, 0.0, Surface::kWhite});
    }
  }
}

// The outer walls of a block from its counter-clockwise footprint.
void Builder::Facades(const std::vector<V2>& poly, int block, double height) {
  const int n = static_cast<int>(poly.size());
  auto convex = [&](int i) {
    const V2 a = poly[(i + n - 1) % n], b = poly[i], c = poly[(i + 1) % n];
    const V2 d0 = b - a, d1 = c - b;
    return d0.x() * d1.y() - d0.y() * d1.x() > 0;
  };
  for (int i = 0; i < n; ++i) {
    Facade f;
    f.block = block;
    f.p0 = poly[i];
    const V2 d = poly[(i + 1) % n] - poly[i];
    f.length = d.norm();
    f.dir = d / f.length;
    f.n = V2(-f.dir.y(), f.dir.x());
    f.t = plan_.t;
    f.height = height;
    f.convex0 = convex(i);
    f.convex1 = convex((i + 1) % n);
    facades_.push_back(f);
  }
}

// An annex against a main facade: a closed block of its own (no way in), one storey or
// the building's height.
bool Builder::Annex() {
  for (int attempt = 0; attempt < 40; ++attempt) {
    const int fi = rng_.Int(0, static_cast<int>(std::count_if(facades_.begin(), facades_.end(),
                                                              [](const Facade& f) { return f.block == 0; })) - 1);
    Facade& f = facades_[fi];
    const double wa = rng_.Uniform(2.0, 5.0), da = rng_.Uniform(1.5, 4.0);
    // Room for a window of the first type and its pier on at least one side.
    const double side = type_a_.width + 0.6 + kPierMin;
    if (f.length < wa + 2 * side + f.Lo() + 0.5) continue;
    const double s0 = rng_.Uniform(f.Lo() + side, f.length - f.Lo() - side - wa), s1 = s0 + wa;
    const Rect r = RectOf(f.At(s0, 0), f.At(s1, -da));
    // Nothing of the building in front of it, and room to pass beyond it.
    const Rect probe = RectOf(f.At(s0 - 1.0, -0.01), f.At(s1 + 1.0, -da - 3.0));
    bool clash = false;
    for (const Rect& p : parts_) clash = clash || probe.Overlaps(p);
    for (const Rect& p : annex_rects_) clash = clash || probe.Overlaps(p.Grown(1.0));
    for (const Rect& p : pillar_rects_) clash = clash || probe.Overlaps(p.Grown(1.0));
    for (const Structure& s : f.structures) clash = clash || (s0 < s.a1 + side && s.a0 < s1 + side);
    if (clash) continue;
    const double ha = plan_.floors > 1 && rng_.Chance(0.5) ? floor_height_ : height_;
    f.structures.push_back({s0, s1, "annex", ha});
    annex_rects_.push_back(r);
    annex_heights_.push_back(ha);
    Facades({{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}}, static_cast<int>(annex_rects_.size()), ha);
    return true;
  }
  return false;
}

// A pillar (pilaster) standing out of a main facade, the building's height.
bool Builder::Pillar() {
  for (int attempt = 0; attempt < 40; ++attempt) {
    const int mains = static_cast<int>(std::count_if(facades_.begin(), facades_.end(), [](const Facade& f) { return f.block == 0; }));
    Facade& f = facades_[rng_.Int(0, mains - 1)];
    const double wp = rng_.Uniform(0.3, 0.8), dp = rng_.Uniform(0.3, 1.0);
    const double side = type_a_.width + 0.6 + kPierMin;
    if (f.length < wp + 2 * side + f.Lo() + 0.5) continue;
    const double s0 = rng_.Uniform(f.Lo() + side, f.length - f.Lo() - side - wp), s1 = s0 + wp;
    const Rect probe = RectOf(f.At(s0 - 1.0, -0.01), f.At(s1 + 1.0, -dp - 3.0));
    bool clash = false;
    for (const Rect& p : parts_) clash = clash || probe.Overlaps(p);
    for (const Rect& p : annex_rects_) clash = clash || probe.Overlaps(p.Grown(1.0));
    for (const Rect& p : pillar_rects_) clash = clash || probe.Overlaps(p.Grown(1.0));
    for (const Structure& s : f.structures) clash = clash || (s0 < s.a1 + side && s.a0 < s1 + side);
    if (clash) continue;
    f.structures.push_back({s0, s1, "pillar", height_});
    pillar_rects_.push_back(RectOf(f.At(s0, 0), f.At(s1, -dp)));
    return true;
  }
  return false;
}

// Rooms: closed rooms split in two by a wall with a doorway, the same on every floor (walls
// that carry the floors above stand on each other).
void Builder::Interior() {
  for (int s = 0; s < plan_.splits; ++s) {
    bool done = false;
    for (int attempt = 0; attempt < 20 && !done; ++attempt) {
      const int ri = rng_.Int(0, static_cast<int>(rooms_.size()) - 1);
      if (!rooms_[ri].closed) continue;
      const Rect r = rooms_[ri].rects[0];
      const bool across_x = r.Width() >= r.Depth();  // the wall cuts the longer side
      const double span = across_x ? r.Width() : r.Depth();
      const double along = across_x ? r.Depth() : r.Width();
      if (span < 2 * kRoomMin + inner_t_ || along < 0.9 + 0.6) continue;
      const double c = rng_.Uniform(kRoomMin, span - kRoomMin - inner_t_) + (across_x ? r.x0 : r.y0);
      const Rect wall = across_x ? Rect{c, r.y0 - 0.05, c + inner_t_, r.y1 + 0.05}
                                 : Rect{r.x0 - 0.05, c, r.x1 + 0.05, c + inner_t_};
      // A wall must not end in a doorway.
      bool clash = false;
      for (const Rect& d : door_rects_) clash = clash || wall.Grown(0.5).Overlaps(d);
      if (clash) continue;
      const double wd = rng_.Uniform(0.9, std::min(1.6, along - 0.6));
      const double d0 = (across_x ? r.y0 : r.x0) + rng_.Uniform(0.3, along - 0.3 - wd);
      const Rect door = across_x ? Rect{c, d0, c + inner_t_, d0 + wd} : Rect{d0, c, d0 + wd, c + inner_t_};
      inner_wall_rects_.push_back(wall);
      door_rects_.push_back(door);
      const Rect a = across_x ? Rect{wall.x0, wall.y0, wall.x1, d0} : Rect{wall.x0, wall.y0, d0, wall.y1};
      const Rect b = across_x ? Rect{wall.x0, d0 + wd, wall.x1, wall.y1} : Rect{d0 + wd, wall.y0, wall.x1, wall.y1};
      for (int k = 0; k < plan_.floors; ++k) {
        const double z0 = FloorZ(k), z1 = FloorZ(k) + Clear() + 0.01;
        const double hd = std::min(rng_.Uniform(2.0, 2.3), Clear() - 0.1);
        for (const Rect& piece : {a, b})
          inner_walls_.push_back({{0.5 * (piece.x0 + piece.x1), 0.5 * (piece.y0 + piece.y1), 0.5 * (z0 + z1)},
                                  {piece.Width(), piece.Depth(), z1 - z0}, 0.0, Surface::kWhite});
        inner_walls_.push_back({{0.5 * (door.x0 + door.x1), 0.5 * (door.y0 + door.y1), 0.5 * (z0 + hd + z1)},
                                {door.Width(), door.Depth(), z1 - z0 - hd}, 0.0, Surface::kWhite});
      }
      const Rect first = across_x ? Rect{r.x0, r.y0, c, r.y1} : Rect{r.x0, r.y0, r.x1, c};
      const Rect second = across_x ? Rect{c + inner_t_, r.y0, r.x1, r.y1} : Rect{r.x0, c + inner_t_, r.x1, r.y1};
      rooms_[ri].rects = {first};
      rooms_.push_back({{second}, true});
      ++splits_done_;
      done = true;
    }
  }
}

// Where interior walls meet a main facade, openings keep 0.3 m away.
void Builder::InteriorHardIntervals() {
  for (Facade& f : facades_) {
    if (f.block != 0) continue;
    const Rect band = f.Band(0, f.length, 0, f.t + 0.1);
    for (const Rect& w : inner_wall_rects_) {
      if (!w.Grown(0.01).Overlaps(band)) continue;
      const double a = f.Along({w.x0, w.y0}), b = f.Along({w.x1, w.y1});
      f.hard.push_back({std::min(a, b) - kPierMin, std::max(a, b) + kPierMin});
    }
  }
}

bool Builder::Free(const Facade& f, double a0, double a1, int floor, double pier) const {
  if (a0 < f.Lo() - 1e-9 || a1 > f.Hi() + 1e-9) return false;
  for (const Interval& h : f.hard)
    if (a0 < h.b && h.a < a1) return false;
  for (const Structure& s : f.structures)
    if (a0 < s.a1 + kPierMin && s.a0 - kPierMin < a1) return false;
  for (const Planned& o : f.openings)
    if (o.floor == floor && a0 < o.a1 + pier && o.a0 - pier < a1) return false;
  return true;
}

int Builder::AddOpening(Facade& f, double a0, double a1, int floor, const WindowType& type, bool type_a, Role role) {
  Planned o;
  o.a0 = a0;
  o.a1 = a1;
  o.floor = floor;
  o.bottom = FloorZ(floor) + type.sill;
  o.height = type.height;
  o.type_a = type_a;
  o.role = role;
  f.openings.push_back(o);
  return static_cast<int>(f.openings.size()) - 1;
}

// The windows a class is about, placed before the ordinary ones.
bool Builder::SpecialWindows() {
  std::vector<int> mains;
  for (int i = 0; i < static_cast<int>(facades_.size()); ++i)
    if (facades_[i].block == 0) mains.push_back(i);
  const double w = type_a_.width;
  if (plan_.corner) {
    bool placed = false;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      const int fi = mains[rng_.Int(0, static_cast<int>(mains.size()) - 1)];
      Facade& f = facades_[fi];
      const bool at_end = rng_.Chance(0.5);
      if (!(at_end ? f.convex1 : f.convex0)) continue;
      const double c = rng_.Uniform(std::max(kPierMin, f.t + 0.05), kCornerWindowDistance);
      const double a0 = at_end ? f.length - c - w : c;
      const int floor = FloorFor();
      if (!Free(f, a0, a0 + w, floor)) continue;
      const int k = AddOpening(f, a0, a0 + w, floor, type_a_, true, Role::kCorner);
      featured_ = {fi, k};
      placed = true;
    }
    if (!placed) return false;
  }
  if (plan_.beside) {
    bool placed = false;
    for (int attempt = 0; attempt < 60 && !placed; ++attempt) {
      const int fi = mains[rng_.Int(0, static_cast<int>(mains.size()) - 1)];
      Facade& f = facades_[fi];
      // Beside a structure's side, or beside the perpendicular wall of an inner corner.
      std::vector<std::pair<double, bool>> sides;  // (along of the structure's face, window to the right of it)
      for (const Structure& s : f.structures) {
        sides.push_back({s.a0, false});
        sides.push_back({s.a1, true});
      }
      if (!plan_.beside_structure_only) {
        if (!f.convex0) sides.push_back({0.0, true});
        if (!f.convex1) sides.push_back({f.length, false});
      }
      if (sides.empty()) continue;
      const auto side = sides[rng_.Int(0, static_cast<int>(sides.size()) - 1)];
      const double d = rng_.Uniform(kPierMin, kBesideWindowDistance);
      const double a0 = side.second ? side.first + d : side.first - d - w;
      const int floor = FloorFor();
      if (!Free(f, a0, a0 + w, floor)) continue;
      const int k = AddOpening(f, a0, a0 + w, floor, type_a_, true, Role::kBeside);
      if (featured_.facade < 0) featured_ = {fi, k};
      placed = true;
    }
    if (!placed) return false;
  }
  if (plan_.divided) {
    bool placed = false;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      const int fi = mains[rng_.Int(0, static_cast<int>(mains.size()) - 1)];
      Facade& f = facades_[fi];
      const double ws = rng_.Uniform(0.6, 1.1), m = rng_.Uniform(0.05, 0.15);
      const double total = 2 * ws + m;
      const int floor = FloorFor();
      const double a0 = rng_.Uniform(f.Lo(), f.Hi() - total);
      if (!Free(f, a0, a0 + total, floor) || !AwayFromEnds(f, a0, a0 + total)) continue;
      // A proper window 3-6 m away (centre to centre) on the same facade, when it fits.
      const double gap = rng_.Uniform(3.0, 6.0);
      const bool right = rng_.Chance(0.5);
      const double c = a0 + 0.5 * total + (right ? gap : -gap);
      const bool proper_fits = Free(f, c - 0.5 * w, c + 0.5 * w, floor) && AwayFromEnds(f, c - 0.5 * w, c + 0.5 * w) &&
                               (c - 0.5 * w >= a0 + total + kPierMin || c + 0.5 * w <= a0 - kPierMin);
      if (plan_.featured_only && !proper_fits) continue;
      const WindowType sash{ws, type_a_.height, type_a_.sill};
      const int ka = AddOpening(f, a0, a0 + ws, floor, sash, false, Role::kDivided);
      const int kb = AddOpening(f, a0 + ws + m, a0 + total, floor, sash, false, Role::kDivided);
      f.openings[ka].pair = kb;
      f.openings[kb].pair = ka;
      if (proper_fits) {
        const int k = AddOpening(f, c - 0.5 * w, c + 0.5 * w, floor, type_a_, true, Role::kProper);
        if (featured_.facade < 0) featured_ = {fi, k};
      }
      placed = true;
    }
    if (!placed) return false;
  }
  if (plan_.obstacle_behind) {
    bool placed = false;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      const int fi = mains[rng_.Int(0, static_cast<int>(mains.size()) - 1)];
      Facade& f = facades_[fi];
      const int floor = FloorFor();
      const double a0 = rng_.Uniform(f.Lo(), f.Hi() - w);
      if (!Free(f, a0, a0 + w, floor) || !AwayFromEnds(f, a0, a0 + w)) continue;
      AddOpening(f, a0, a0 + w, floor, type_a_, true, Role::kBlocked);
      placed = true;
    }
    if (!placed) return false;
  }
  return true;
}

// Ordinary windows: a row per facade, the same on every floor (windows stand above each
// other), clear of the ends and structures by the plan's margin; some left out.
void Builder::RegularWindows() {
  for (Facade& f : facades_) {
    if (f.block != 0 || rng_.Chance(plan_.p_blank)) continue;
    const bool use_b = plan_.type_b && rng_.Chance(0.5);
    const WindowType& type = use_b ? type_b_ : type_a_;
    const double pier = kPierMin + 2.7 * std::pow(rng_.Uniform(), 2);  // most piers small
    const double m = plan_.regular_margin;
    std::vector<Interval> blocked = f.hard;
    for (const Structure& s : f.structures) blocked.push_back({s.a0 - m, s.a1 + m});
    const double lo = std::max(m, f.Lo()), hi = std::min(f.length - m, f.Hi());
    std::vector<double> starts;
    for (const Interval& free : Subtract(lo, hi, blocked)) {
      const double len = free.b - free.a;
      const int n = static_cast<int>(std::floor((len + pier) / (type.width + pier)));
      if (n < 1) continue;
      const double group = n * type.width + (n - 1) * pier;
      const double a = free.a + rng_.Uniform(0.0, len - group);
      for (int i = 0; i < n; ++i) starts.push_back(a + i * (type.width + pier));
    }
    for (int k = 0; k < plan_.floors; ++k)
      for (double a0 : starts)
        if (!rng_.Chance(0.1) && Free(f, a0, a0 + type.width, k)) AddOpening(f, a0, a0 + type.width, k, type, !use_b, Role::kRegular);
  }
}

// Open, covered or closed; the class's windows open and at least one flyable window.
bool Builder::States() {
  std::vector<std::pair<int, int>> all;
  for (int fi = 0; fi < static_cast<int>(facades_.size()); ++fi)
    for (int k = 0; k < static_cast<int>(facades_[fi].openings.size()); ++k) all.push_back({fi, k});
  if (all.empty()) return false;
  for (auto [fi, k] : all) facades_[fi].openings[k].state = rng_.Chance(0.5) ? OpeningState::kCovered : OpeningState::kClosed;
  if (plan_.no_open) return true;
  auto at = [&](std::pair<int, int> p) -> Planned& { return facades_[p.first].openings[p.second]; };
  // The special windows.
  for (auto p : all) {
    Planned& o = at(p);
    if (o.role == Role::kRegular || o.state == OpeningState::kOpen) continue;
    bool open = plan_.featured_only || rng_.Chance(plan_.p_special_open);
    if (o.role == Role::kBlocked) open = true;  // it only matters open
    if (!open) continue;
    o.state = OpeningState::kOpen;
    if (o.role == Role::kDivided) at({p.first, o.pair}).state = OpeningState::kOpen;
  }
  if (!plan_.featured_only)
    for (auto p : all)
      if (at(p).role == Role::kRegular && rng_.Chance(plan_.p_open)) at(p).state = OpeningState::kOpen;
  // One flyable window at least: the class's own, or one drawn.
  bool any = false;
  for (auto p : all) any = any || Flyable(at(p));
  if (any) {
    if (featured_.facade < 0)
      for (auto p : all)
        if (Flyable(at(p))) {
          featured_ = {p.first, p.second};
          break;
        }
    return true;
  }
  // Draw one: on an upper floor for multi_floor, on the feature floor for the other
  // classes about one window, 3 m at least from a blocked window.
  std::vector<std::pair<int, int>> eligible;
  for (auto p : all) {
    const Planned& o = at(p);
    if (!o.type_a || o.role == Role::kDivided || o.role == Role::kBlocked) continue;
    if (plan_.open_upper && o.floor < 1) continue;
    // The classes about one window keep it on their floor (the ground floor).
    if (plan_.featured_only && !plan_.open_upper && plan_.feature_floor >= 0 && o.floor != plan_.feature_floor) continue;
    bool near_blocked = false;
    for (const Planned& q : facades_[p.first].openings)
      near_blocked = near_blocked || (q.role == Role::kBlocked && q.floor == o.floor && std::abs(q.a0 - o.a0) < 3.0);
    if (near_blocked) continue;
    eligible.push_back(p);
  }
  if (eligible.empty()) return false;
  const auto p = eligible[rng_.Int(0, static_cast<int>(eligible.size()) - 1)];
  at(p).state = OpeningState::kOpen;
  featured_ = {p.first, p.second};
  return true;
}

// The obstacle behind a window, then cupboards and tables by the walls and columns, out
// of the zones behind windows and in front of doorways, with room to pass between.
bool Builder::Furniture() {
  const double clear = Clear();
  auto surface = [&]() {
    const double u = rng_.Uniform();
    return u < 0.6 ? Surface::kWhite : u < 0.9 ? Surface::kDark : Surface::kBlack;
  };
  std::vector<std::vector<Rect>> keep_out(plan_.floors), placed(plan_.floors);
  for (const Rect& d : door_rects_)
    for (auto& k : keep_out) k.push_back(d.Grown(1.2));
  for (const Facade& f : facades_)
    for (const Planned& o : f.openings)
      if (o.role != Role::kBlocked)
        keep_out[o.floor].push_back(f.Band(o.a0 - 0.4, o.a1 + 0.4, 0, kWindowZoneDepth + f.t));
  auto box = [&](const Rect& r, int k, double h, Surface s) {
    obstacles_.push_back({{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), FloorZ(k) + 0.5 * h}, {r.Width(), r.Depth(), h}, 0.0, s});
    placed[k].push_back(r);
  };
  auto fits = [&](const Rect& r, int k, const Room& room) {
    bool inside = false;
    for (const Rect& rr : room.rects) inside = inside || rr.Contains(r);
    if (!inside) return false;
    for (const Rect& z : keep_out[k])
      if (z.Overlaps(r)) return false;
    for (const Rect& z : placed[k])
      if (z.Grown(0.8).Overlaps(r)) return false;
    return true;
  };
  // The obstacle behind a window: a cabinet 0.5-1.2 m inside over 30-70 % of its width,
  // as high as the window's top or more.
  for (const Facade& f : facades_)
    for (const Planned& o : f.openings) {
      if (o.role != Role::kBlocked) continue;
      const int room = RoomAt(Behind(f, o, 0.3));
      if (room < 0) return false;
      // Inside the room, out of the other windows' zones (a cabinet near a corner must not
      // stand behind the next facade's window too).
      Rect r;
      bool ok = false;
      for (int attempt = 0; attempt < 10 && !ok; ++attempt) {
        const double w = o.a1 - o.a0, frac = rng_.Uniform(0.3, 0.7);
        const bool left = rng_.Chance(0.5);
        const double b = f.t + rng_.Uniform(0.5, 1.2), dep = rng_.Uniform(0.4, 0.6);
        r = left ? f.Band(o.a0, o.a0 + frac * w, b, b + dep) : f.Band(o.a1 - frac * w, o.a1, b, b + dep);
        ok = false;
        for (const Rect& rr : rooms_[room].rects) ok = ok || rr.Contains(r);
        for (const Rect& z : keep_out[o.floor]) ok = ok && !z.Overlaps(r);
      }
      if (!ok) return false;
      const double top = std::min(clear - 0.05, o.bottom - FloorZ(o.floor) + o.height + rng_.Uniform(0.0, 0.5));
      box(r, o.floor, top, surface());
      ++furniture_;
    }
  for (const Facade& f : facades_)  // nothing else behind those windows
    for (const Planned& o : f.openings)
      if (o.role == Role::kBlocked) keep_out[o.floor].push_back(f.Band(o.a0 - 0.4, o.a1 + 0.4, 0, kWindowZoneDepth + f.t));
  for (int k = 0; k < plan_.floors; ++k) {
    const int n = plan_.furniture_max > 0 ? rng_.Int(1, plan_.furniture_max) : 0;
    for (int i = 0; i < n; ++i) {
      for (int attempt = 0; attempt < 30; ++attempt) {
        const Room& room = rooms_[rng_.Int(0, static_cast<int>(rooms_.size()) - 1)];
        const Rect& rr = room.rects[rng_.Int(0, static_cast<int>(room.rects.size()) - 1)];
        Rect r;
        double h;
        if (rng_.Chance(0.6)) {  // a cupboard against a side
          const double len = rng_.Uniform(0.6, 2.0), dep = rng_.Uniform(0.4, 0.8);
          h = rng_.Uniform(0.7, std::min(2.0, clear - 0.1));
          const int side = rng_.Int(0, 3);
          if (side < 2) {
            if (rr.Depth() < len + 0.1) continue;
            const double y = rng_.Uniform(rr.y0 + 0.02, rr.y1 - 0.02 - len);
            r = side == 0 ? Rect{rr.x0 + 0.02, y, rr.x0 + 0.02 + dep, y + len} : Rect{rr.x1 - 0.02 - dep, y, rr.x1 - 0.02, y + len};
          } else {
            if (rr.Width() < len + 0.1) continue;
            const double x = rng_.Uniform(rr.x0 + 0.02, rr.x1 - 0.02 - len);
            r = side == 2 ? Rect{x, rr.y0 + 0.02, x + len, rr.y0 + 0.02 + dep} : Rect{x, rr.y1 - 0.02 - dep, x + len, rr.y1 - 0.02};
          }
        } else {  // a table, 1 m at least from the sides
          const double a = rng_.Uniform(0.8, 1.6), b = rng_.Uniform(0.6, 1.0);
          h = rng_.Uniform(0.7, 0.8);
          if (rr.Width() < a + 2.0 || rr.Depth() < b + 2.0) continue;
          const double x = rng_.Uniform(rr.x0 + 1.0, rr.x1 - 1.0 - a), y = rng_.Uniform(rr.y0 + 1.0, rr.y1 - 1.0 - b);
          r = {x, y, x + a, y + b};
        }
        if (!fits(r, k, room)) continue;
        box(r, k, h, surface());
        ++furniture_;
        break;
      }
    }
    const int nc = plan_.columns_max > 0 ? rng_.Int(1, plan_.columns_max) : 0;
    for (int i = 0; i < nc; ++i) {
      for (int attempt = 0; attempt < 30; ++attempt) {
        const Room& room = rooms_[rng_.Int(0, static_cast<int>(rooms_.size()) - 1)];
        const Rect& rr = room.rects[rng_.Int(0, static_cast<int>(room.rects.size()) - 1)];
        const double c = rng_.Uniform(0.3, 0.6);
        if (rr.Width() < c + 2.4 || rr.Depth() < c + 2.4) continue;
        const double x = rng_.Uniform(rr.x0 + 1.2, rr.x1 - 1.2 - c), y = rng_.Uniform(rr.y0 + 1.2, rr.y1 - 1.2 - c);
        const Rect r{x, y, x + c, y + c};
        if (!fits(r, k, room)) continue;
        box(r, k, clear + 0.01, Surface::kWhite);
        ++columns_;
        break;
      }
    }
  }
  return true;
}

// Smoke filling the room behind the class's open window, or a plume before its facade.
bool Builder::Smoke() {
  if (!plan_.smoke_inside && !plan_.smoke_outside) return true;
  int fi = featured_.facade, k = featured_.opening;
  if (fi < 0) {  // mixed without its own window: a random window's room or facade
    std::vector<std::pair<int, int>> all;
    for (int i = 0; i < static_cast<int>(facades_.size()); ++i)
      for (int j = 0; j < static_cast<int>(facades_[i].openings.size()); ++j) all.push_back({i, j});
    if (all.empty()) return false;
    std::tie(fi, k) = all[rng_.Int(0, static_cast<int>(all.size()) - 1)];
  }
  const Facade& f = facades_[fi];
  const Planned& o = f.openings[k];
  if (plan_.smoke_inside) {
    const int room = RoomAt(Behind(f, o, 0.3));
    if (room < 0) return false;
    const double density = rng_.Uniform(0.3, 1.5);
    for (const Rect& r : rooms_[room].rects)
      smoke_.push_back({{{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), FloorZ(o.floor) + 0.5 * Clear()},
                         {r.Width(), r.Depth(), Clear()}, 0.0, Surface::kWhite},
                        density});
    for (Facade& g : facades_)
      for (Planned& q : g.openings)
        if (q.floor == o.floor && RoomAt(Behind(g, q, 0.3)) == room) q.smoke_behind = true;
    smoke_inside_ = true;
  }
  if (plan_.smoke_outside) {
    const double c = 0.5 * (o.a0 + o.a1) + rng_.Uniform(-1.0, 1.0), w = rng_.Uniform(2.0, 6.0);
    const double out0 = 0.3, out1 = 0.3 + rng_.Uniform(2.0, 5.0);
    const Rect r = f.Band(c - 0.5 * w, c + 0.5 * w, -out0, -out1);
    const double top = std::min(height_, o.bottom + o.height + rng_.Uniform(1.0, 4.0));
    smoke_.push_back({{{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 0.5 * top}, {r.Width(), r.Depth(), top}, 0.0, Surface::kWhite},
                      rng_.Uniform(0.2, 1.0)});
    smoke_outside_rects_.push_back(r);
    smoke_outside_ = true;
  }
  return true;
}

// Anywhere 3-12 m from the building (uniform over that area), out of the smoke; facing
// the building (within 30 deg of the nearest point) 60 % of the time, else any heading.
bool Builder::Start() {
  std::vector<Rect> solid = parts_;
  solid.insert(solid.end(), annex_rects_.begin(), annex_rects_.end());
  solid.insert(solid.end(), pillar_rects_.begin(), pillar_rects_.end());
  Rect box = solid[0];
  for (const Rect& r : solid) box = {std::min(box.x0, r.x0), std::min(box.y0, r.y0), std::max(box.x1, r.x1), std::max(box.y1, r.y1)};
  box = box.Grown(kStartClearMax);
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const V2 p(rng_.Uniform(box.x0, box.x1), rng_.Uniform(box.y0, box.y1));
    double d = kInf;
    V2 nearest = p;
    for (const Rect& r : solid) {
      const double dr = r.Distance(p);
      if (dr < d) d = dr, nearest = r.Nearest(p);
    }
    if (d < kStartClearMin || d > kStartClearMax) continue;
    bool in_smoke = false;
    for (const Rect& r : smoke_outside_rects_) in_smoke = in_smoke || r.Distance(p) < 1.0;
    if (in_smoke) continue;
    start_ = p;
    start_distance_ = d;
    start_z_ = rng_.Uniform(0.8, 2.5);
    const double towards = std::atan2(nearest.y() - p.y(), nearest.x() - p.x());
    start_facing_ = rng_.Chance(0.6);
    start_yaw_ = start_facing_ ? towards + rng_.Uniform(-kPi / 6, kPi / 6) : rng_.Uniform(-kPi, kPi);
    start_facing_ = std::abs(std::remainder(start_yaw_ - towards, 2 * kPi)) <= kPi / 6;
    return true;
  }
  return false;
}

bool Builder::Build() {
  Footprint();
  // Window types: the first one flyable (1.3-2.6 x 1.0-2.0 m), the second 1.0-2.6 x
  // 0.8-2.0 m; sills 0.3-1.2 m and 0.15 m of lintel below the slab at least.
  const double clear = Clear();
  auto type = [&](double w_lo, double h_lo) {
    WindowType t;
    t.width = rng_.Uniform(w_lo, 2.6);
    t.height = rng_.Uniform(h_lo, std::min(2.0, clear - 0.45));
    t.sill = rng_.Uniform(0.3, std::min(1.2, clear - t.height - 0.15));
    return t;
  };
  type_a_ = type(kFlyableWidth, kFlyableHeight);
  type_b_ = type(1.0, 0.8);
  for (int i = 0; i < plan_.annexes; ++i)
    if (!Annex()) return false;
  for (int i = 0; i < plan_.pillars; ++i)
    if (!Pillar()) return false;
  Interior();
  if (plan_.needs_doorway && door_rects_.empty()) return false;
  InteriorHardIntervals();
  if (!SpecialWindows()) return false;
  RegularWindows();
  if (!States()) return false;
  if (!Furniture()) return false;
  if (!Smoke()) return false;
  return Start();
}

// --- from the building's frame to a World

double Q(double v) {  // 0.1 mm: short numbers in the file, far below every margin
  const double q = std::round(v * 1e4) / 1e4;
  return q == 0.0 ? 0.0 : q;
}

GeneratedWorld Builder::Finish(std::uint64_t seed, const std::string& requested) {
  GeneratedWorld g;
  g.seed = seed;
  g.requested_class = requested;
  g.world_class = plan_.world_class;
  World& w = g.world;
  w.name = "generated " + plan_.world_class + " " + std::to_string(seed);
  w.sun = plan_.sun;
  // The building's frame: centred on its bounding box, turned by a random heading.
  Rect bb = parts_[0];
  for (const auto* list : {&parts_, &annex_rects_, &pillar_rects_})
    for (const Rect& r : *list) bb = {std::min(bb.x0, r.x0), std::min(bb.y0, r.y0), std::max(bb.x1, r.x1), std::max(bb.y1, r.y1)};
  const V2 centre(0.5 * (bb.x0 + bb.x1), 0.5 * (bb.y0 + bb.y1));
  const double psi = rng_.Uniform(-kPi, kPi);
  const double cp = std::cos(psi), sp = std::sin(psi);
  auto to_world = [&](const V2& p) {
    const V2 d = p - centre;
    return V2(Q(cp * d.x() - sp * d.y()), Q(sp * d.x() + cp * d.y()));
  };
  auto box = [&](const LocalBox& b) {
    Box out;
    const V2 c = to_world(b.center.head<2>());
    out.center = {c.x(), c.y(), Q(b.center.z())};
    out.size = {Q(b.size.x()), Q(b.size.y()), Q(b.size.z())};
    out.yaw = std::remainder(b.yaw + psi, 2 * kPi);
    out.surface = b.surface;
    return out;
  };
  // Outer walls with their openings, in facade order (the main building's first).
  for (int fi = 0; fi < static_cast<int>(facades_.size()); ++fi) {
    Facade& f = facades_[fi];
    const double lo = f.convex0 ? 0.0 : -f.t, hi = f.convex1 ? f.length : f.length + f.t;
    const V2 c = f.At(0.5 * (lo + hi), 0.5 * f.t);
    Wall wall;
    wall.box = box({{c.x(), c.y(), 0.5 * f.height}, {hi - lo, f.t, f.height}, f.Yaw(), Surface::kWhite});
    std::sort(f.openings.begin(), f.openings.end(), [](const Planned& a, const Planned& b) {
      return a.floor != b.floor ? a.floor < b.floor : a.a0 < b.a0;
    });
    // Sorting moved the sashes: find each one's partner again by adjacency.
    for (std::size_t k = 0; k < f.openings.size(); ++k) {
      f.openings[k].pair = -1;
      if (f.openings[k].role != Role::kDivided) continue;
      if (k + 1 < f.openings.size() && f.openings[k + 1].role == Role::kDivided && f.openings[k + 1].floor == f.openings[k].floor &&
          f.openings[k + 1].a0 - f.openings[k].a1 < 0.2)
        f.openings[k].pair = static_cast<int>(k + 1);
      if (k > 0 && f.openings[k - 1].role == Role::kDivided && f.openings[k - 1].floor == f.openings[k].floor &&
          f.openings[k].a0 - f.openings[k - 1].a1 < 0.2)
        f.openings[k].pair = static_cast<int>(k - 1);
    }
    std::map<int, int> count;
    for (Planned& o : f.openings) {
      Opening op;
      const char* tag = o.role == Role::kCorner    ? "_corner"
                        : o.role == Role::kBeside  ? "_beside"
                        : o.role == Role::kDivided ? (o.pair >= 0 && f.openings[o.pair].a0 > o.a0 ? "_sash_a" : "_sash_b")
                        : o.role == Role::kProper  ? "_proper"
                        : o.role == Role::kBlocked ? "_blocked"
                                                   : "";
      op.name = "w" + std::to_string(fi + 1) + "_f" + std::to_string(o.floor) + "_" + std::to_string(++count[o.floor]) + tag;
      o.name = op.name;
      op.offset = Q(0.5 * (o.a0 + o.a1) - 0.5 * (lo + hi));
      op.width = Q(o.a1 - o.a0);
      op.height = Q(o.height);
      op.z = Q(o.bottom + 0.5 * o.height);
      op.state = o.state;
      wall.openings.push_back(op);
    }
    w.walls.push_back(wall);
  }
  for (const LocalBox& b : inner_walls_) {
    Wall wall;
    wall.box = box(b);
    w.walls.push_back(wall);
  }
  // Slabs between floors and the roofs, over the whole footprint (inside the walls too).
  for (int k = 1; k < plan_.floors; ++k)
    for (const Rect& r : parts_)
      w.floors.push_back(box({{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), FloorZ(k) - 0.5 * slab_}, {r.Width(), r.Depth(), slab_}, 0.0}));
  for (const Rect& r : parts_)
    w.ceilings.push_back(box({{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), height_ - 0.5 * slab_}, {r.Width(), r.Depth(), slab_}, 0.0}));
  for (std::size_t i = 0; i < annex_rects_.size(); ++i) {
    const Rect& r = annex_rects_[i];
    w.ceilings.push_back(
        box({{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), annex_heights_[i] - 0.5 * slab_}, {r.Width(), r.Depth(), slab_}, 0.0}));
  }
  for (const Rect& r : pillar_rects_)
    w.obstacles.push_back(box({{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 0.5 * height_}, {r.Width(), r.Depth(), height_}, 0.0}));
  for (const LocalBox& b : obstacles_) w.obstacles.push_back(box(b));
  for (const auto& [b, density] : smoke_) {
    SmokeVolume s;
    s.box = box(b);
    s.density = Q(density);
    w.smoke.push_back(s);
  }
  const V2 s = to_world(start_);
  w.start.position = {s.x(), s.y(), Q(start_z_)};
  w.start.yaw = std::remainder(start_yaw_ + psi, 2 * kPi);
  // The geofence: the building's turned bounding box and 18 m around it.
  Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
  for (const V2& corner : {V2(bb.x0, bb.y0), V2(bb.x1, bb.y0), V2(bb.x1, bb.y1), V2(bb.x0, bb.y1)}) {
    lo = lo.cwiseMin(to_world(corner));
    hi = hi.cwiseMax(to_world(corner));
  }
  w.bounds_min = {std::floor(lo.x() - kBoundsMargin), std::floor(lo.y() - kBoundsMargin), -1.0};
  w.bounds_max = {std::ceil(hi.x() + kBoundsMargin), std::ceil(hi.y() + kBoundsMargin), std::ceil(height_ + 5.0)};
  // What a mission may know: every window size at every altitude, once.
  for (const Wall& wall : w.walls)
    for (const Opening& o : wall.openings) {
      bool known = false;
      for (const AprioriWindow& a : w.apriori)
        known = known || (std::abs(a.width - o.width) < 1e-6 && std::abs(a.height - o.height) < 1e-6 && std::abs(a.altitude - o.z) < 1e-6);
      if (!known) w.apriori.push_back({o.width, o.height, o.z});
    }
  // Conditions: the mean wind's drag as an acceleration (0-1 m/s^2, about a 0-7 m/s wind
  // on a 3 kg multirotor), gusts and localisation noise around the simulator's defaults.
  if (plan_.wind) {
    WindSpec ws;
    const double a = rng_.Uniform(-kPi, kPi), m = rng_.Uniform(0.0, 1.0);
    ws.mean = {Q(m * std::cos(a)), Q(m * std::sin(a))};
    ws.gust_sigma = Q(rng_.Uniform(0.1, 0.8));
    ws.correlation_time = Q(rng_.Uniform(1.0, 5.0));
    w.wind = ws;
  }
  if (plan_.localisation) {
    LocalisationSpec ls;
    ls.sigma_outside = Q(rng_.Uniform(0.05, 0.5));
    ls.sigma_inside = Q(rng_.Uniform(0.01, 0.1));
    ls.correlation_time = Q(rng_.Uniform(5.0, 60.0));
    ls.sigma_yaw = Q(rng_.Uniform(0.002, 0.02));
    w.localisation = ls;
  }

  // Metadata, from the layout (the tests measure the same on the World's solids).
  WorldFeatures& ft = g.features;
  ft.footprint = plan_.footprint;
  ft.floors = plan_.floors;
  ft.outer_walls = static_cast<int>(facades_.size());
  ft.floor_height = Q(floor_height_);
  ft.wall_thickness = Q(plan_.t);
  ft.rooms = static_cast<int>(rooms_.size()) * plan_.floors;
  ft.doorways = static_cast<int>(door_rects_.size()) * plan_.floors;
  ft.columns = columns_;
  ft.furniture = furniture_;
  ft.annexes = static_cast<int>(annex_rects_.size());
  ft.pillars = static_cast<int>(pillar_rects_.size());
  ft.smoke_inside = smoke_inside_;
  ft.smoke_outside = smoke_outside_;
  ft.sun = plan_.sun;
  ft.wind = plan_.wind;
  ft.localisation = plan_.localisation;
  ft.start_distance = Q(start_distance_);
  ft.start_facing = start_facing_;
  for (int fi = 0; fi < static_cast<int>(facades_.size()); ++fi) {
    const Facade& f = facades_[fi];
    const Wall& wall = w.walls[fi];
    for (std::size_t k = 0; k < f.openings.size(); ++k) {
      const Planned& o = f.openings[k];
      const Opening& op = wall.openings[k];
      GeneratedWindow gw;
      gw.name = op.name;
      gw.wall = fi;
      gw.floor = o.floor;
      gw.state = o.state;
      gw.width = op.width;
      gw.height = op.height;
      const Eigen::Vector3d ax(std::cos(wall.box.yaw), std::sin(wall.box.yaw), 0.0);
      gw.center = Eigen::Vector3d(wall.box.center.x(), wall.box.center.y(), op.z) + op.offset * ax;
      gw.yaw = std::remainder(wall.box.yaw + kPi / 2, 2 * kPi);
      const double d0 = o.a0, d1 = f.length - o.a1;
      if (f.convex0) gw.corner_distance = std::min(gw.corner_distance, d0);
      if (f.convex1) gw.corner_distance = std::min(gw.corner_distance, d1);
      auto beside = [&](double d, const std::string& kind) {
        if (d < gw.beside_distance) gw.beside_distance = d, gw.beside = kind;
      };
      if (!f.convex0) beside(d0, "inner_corner");
      if (!f.convex1) beside(d1, "inner_corner");
      for (const Structure& s : f.structures)
        if (o.bottom < s.top) beside(s.a1 <= o.a0 ? o.a0 - s.a1 : s.a0 - o.a1, s.kind);
      gw.corner_distance = gw.corner_distance < kInf ? Q(gw.corner_distance) : kInf;
      gw.beside_distance = gw.beside_distance < kInf ? Q(gw.beside_distance) : kInf;
      gw.divided = o.role == Role::kDivided;
      gw.obstacle_behind = o.role == Role::kBlocked;
      gw.smoke_behind = o.smoke_behind;
      gw.flyable = Flyable(o);
      ++ft.windows;
      ft.open += o.state == OpeningState::kOpen;
      ft.covered += o.state == OpeningState::kCovered;
      ft.closed += o.state == OpeningState::kClosed;
      ft.flyable += gw.flyable;
      const bool corner = gw.corner_distance <= kCornerWindowDistance + 1e-9;
      const bool by = gw.beside_distance <= kBesideWindowDistance + 1e-9;
      ft.corner_windows += corner;
      ft.corner_flyable += corner && gw.flyable;
      ft.beside_windows += by;
      ft.beside_flyable += by && gw.flyable;
      ft.divided += gw.divided && o.pair > static_cast<int>(k);
      ft.obstacle_behind += gw.obstacle_behind;
      // Piers: to the next opening on the same floor, unless it is this one's other sash.
      if (k + 1 < f.openings.size() && f.openings[k + 1].floor == o.floor && o.pair != static_cast<int>(k + 1))
        ft.min_pier = std::min(ft.min_pier, Q(f.openings[k + 1].a0 - o.a1));
      g.windows.push_back(gw);
    }
  }
  return g;
}

// --- numbers and text

std::string Num(double v) {
  if (v == 0.0) return "0";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Vec(const Eigen::Vector3d& v) { return "{" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "}"; }

std::string BoxFields(const Box& b, bool with_surface = true) {
  std::string s = "center = " + Vec(b.center) + ", size = " + Vec(b.size);
  if (b.yaw != 0.0) s += ", yaw = " + Num(b.yaw);
  if (with_surface && b.surface != Surface::kWhite) s += std::string(", surface = \"") + ToString(b.surface) + "\"";
  if (with_surface && b.sunlit) s += ", sunlit = true";
  return s;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Json(double v) { return std::isfinite(v) ? Num(v) : "null"; }

}  // namespace

const std::vector<std::string>& WorldClasses() { return kClasses; }

bool IsWorldClass(const std::string& world_class) {
  return std::find(kClasses.begin(), kClasses.end(), world_class) != kClasses.end();
}

GeneratedWorld GenerateWorld(std::uint64_t seed, const std::string& world_class) {
  if (!IsWorldClass(world_class)) {
    std::string known;
    for (const auto& c : kClasses) known += (known.empty() ? "" : ", ") + c;
    throw std::invalid_argument("unknown world class '" + world_class + "' (known: " + known + ")");
  }
  // One stream per (class, seed): seed 5 of "corner" is not seed 5 of "simple" moved.
  Rng rng(seed * 0x9E3779B97F4A7C15ull ^ Fnv1a(world_class));
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Plan plan = MakePlan(world_class, rng);
    Builder b(rng, plan);
    if (!b.Build()) continue;
    GeneratedWorld g = b.Finish(seed, world_class);
    const std::string geometry = ValidateGeometry(g.world);
    if (!geometry.empty())
      throw std::logic_error("world generator: seed " + std::to_string(seed) + " class " + world_class + ": " + geometry);
    const WorldFeatures& f = g.features;
    std::ostringstream header;
    header << "Generated by the uavm world generator (drivers/sim/world_generator.cc, docs/worlds.md):\n"
           << "seed " << seed << ", class " << world_class << ".\n"
           << f.footprint << ", " << f.floors << " floor(s) of " << f.floor_height << " m, walls " << f.wall_thickness
           << " m, " << f.rooms << " room(s), " << f.doorways << " doorway(s), " << f.columns << " column(s), "
           << f.furniture << " furniture, " << f.annexes << " annex(es), " << f.pillars << " pillar(s);\n"
           << f.windows << " windows: " << f.open << " open (" << f.flyable << " flyable), " << f.covered << " covered, "
           << f.closed << " closed; " << f.corner_windows << " at a corner, " << f.beside_windows << " beside structure, "
           << f.divided << " divided, " << f.obstacle_behind << " with an obstacle behind;\n"
           << "smoke " << (f.smoke_inside ? "inside" : "") << (f.smoke_inside && f.smoke_outside ? " and " : "")
           << (f.smoke_outside ? "outside" : "") << (!f.smoke_inside && !f.smoke_outside ? "none" : "") << ", sun "
           << (f.sun ? "on" : "off") << ", wind " << (f.wind ? "on" : "off") << ", localisation noise "
           << (f.localisation ? "set" : "default") << "; start " << f.start_distance << " m from the building"
           << (f.start_facing ? ", facing it" : "") << ".";
    g.lua = WorldToLua(g.world, header.str());
    return g;
  }
  throw std::logic_error("world generator: no layout fitted for seed " + std::to_string(seed) + " class " + world_class);
}

std::string WorldToLua(const World& w, const std::string& header) {
  std::ostringstream s;
  if (!header.empty()) {
    std::istringstream lines(header);
    for (std::string line; std::getline(lines, line);) s << "-- " << line << "\n";
  }
  s << "return {\n";
  s << "  name = " << Quote(w.name) << ",\n";
  s << "  sun = " << (w.sun ? "true" : "false") << ",\n";
  if (!w.ground) s << "  ground = false,\n";
  else {
    s << "  ground = { z = " << Num(w.ground_z);
    if (w.ground_surface != Surface::kWhite) s << ", surface = \"" << ToString(w.ground_surface) << "\"";
    s << " },\n";
  }
  s << "  bounds = { min = " << Vec(w.bounds_min) << ", max = " << Vec(w.bounds_max) << " },\n";
  s << "  walls = {\n";
  for (const Wall& wall : w.walls) {
    s << "    { " << BoxFields(wall.box);
    if (!wall.openings.empty()) {
      s << ",\n      openings = {\n";
      for (const Opening& o : wall.openings)
        s << "        { name = " << Quote(o.name) << ", offset = " << Num(o.offset) << ", z = " << Num(o.z)
          << ", width = " << Num(o.width) << ", height = " << Num(o.height) << ", state = \"" << ToString(o.state)
          << "\" },\n";
      s << "      } },\n";
    } else {
      s << " },\n";
    }
  }
  s << "  },\n";
  const std::pair<const char*, const std::vector<Box>*> lists[] = {
      {"floors", &w.floors}, {"ceilings", &w.ceilings}, {"obstacles", &w.obstacles}};
  for (const auto& [key, list] : lists) {
    s << "  " << key << " = {\n";
    for (const Box& b : *list) s << "    { " << BoxFields(b) << " },\n";
    s << "  },\n";
  }
  s << "  smoke = {\n";
  for (const SmokeVolume& v : w.smoke) s << "    { " << BoxFields(v.box, false) << ", density = " << Num(v.density) << " },\n";
  s << "  },\n";
  s << "  start = { position = " << Vec(w.start.position) << ", yaw = " << Num(w.start.yaw) << " },\n";
  s << "  apriori_windows = {\n";
  for (const AprioriWindow& a : w.apriori)
    s << "    { width = " << Num(a.width) << ", height = " << Num(a.height) << ", altitude = " << Num(a.altitude) << " },\n";
  s << "  },\n";
  if (w.wind)
    s << "  wind = { mean = {" << Num(w.wind->mean.x()) << ", " << Num(w.wind->mean.y()) << "}, gust_sigma = "
      << Num(w.wind->gust_sigma) << ", correlation_time = " << Num(w.wind->correlation_time) << " },\n";
  if (w.localisation)
    s << "  localisation = { sigma_outside = " << Num(w.localisation->sigma_outside) << ", sigma_inside = "
      << Num(w.localisation->sigma_inside) << ", correlation_time = " << Num(w.localisation->correlation_time)
      << ", sigma_yaw = " << Num(w.localisation->sigma_yaw) << " },\n";
  s << "}\n";
  return s.str();
}

std::string GeneratedWorldJson(const GeneratedWorld& g) {
  const WorldFeatures& f = g.features;
  std::ostringstream s;
  auto b = [](bool v) { return v ? "true" : "false"; };
  s << "{\"seed\":" << g.seed << ",\"class\":" << Quote(g.world_class) << ",\"name\":" << Quote(g.world.name)
    << ",\"features\":{\"footprint\":" << Quote(f.footprint) << ",\"floors\":" << f.floors
    << ",\"floor_height\":" << Json(f.floor_height) << ",\"wall_thickness\":" << Json(f.wall_thickness)
    << ",\"rooms\":" << f.rooms << ",\"doorways\":" << f.doorways << ",\"columns\":" << f.columns
    << ",\"furniture\":" << f.furniture << ",\"annexes\":" << f.annexes << ",\"pillars\":" << f.pillars
    << ",\"windows\":" << f.windows << ",\"open\":" << f.open << ",\"covered\":" << f.covered << ",\"closed\":" << f.closed
    << ",\"flyable\":" << f.flyable << ",\"corner_windows\":" << f.corner_windows << ",\"corner_flyable\":" << f.corner_flyable
    << ",\"beside_windows\":" << f.beside_windows << ",\"beside_flyable\":" << f.beside_flyable << ",\"divided\":" << f.divided
    << ",\"obstacle_behind\":" << f.obstacle_behind << ",\"smoke_inside\":" << b(f.smoke_inside)
    << ",\"smoke_outside\":" << b(f.smoke_outside) << ",\"sun\":" << b(f.sun) << ",\"wind\":" << b(f.wind)
    << ",\"localisation\":" << b(f.localisation) << ",\"min_pier\":" << Json(f.min_pier)
    << ",\"start_distance\":" << Json(f.start_distance) << ",\"start_facing\":" << b(f.start_facing) << "},\"windows\":[";
  for (std::size_t i = 0; i < g.windows.size(); ++i) {
    const GeneratedWindow& w = g.windows[i];
    s << (i ? "," : "") << "{\"name\":" << Quote(w.name) << ",\"wall\":" << w.wall + 1 << ",\"floor\":" << w.floor
      << ",\"state\":\"" << ToString(w.state) << "\",\"width\":" << Json(w.width) << ",\"height\":" << Json(w.height)
      << ",\"center\":[" << Json(w.center.x()) << "," << Json(w.center.y()) << "," << Json(w.center.z())
      << "],\"yaw\":" << Json(w.yaw) << ",\"corner_distance\":" << Json(w.corner_distance)
      << ",\"beside_distance\":" << Json(w.beside_distance) << ",\"beside\":" << Quote(w.beside)
      << ",\"divided\":" << b(w.divided) << ",\"obstacle_behind\":" << b(w.obstacle_behind)
      << ",\"smoke_behind\":" << b(w.smoke_behind) << ",\"flyable\":" << b(w.flyable) << "}";
  }
  s << "]}";
  return s.str();
}

WorldClassStatistics ComputeWorldClassStatistics(const std::string& world_class, std::uint64_t first_seed,
                                                 std::uint64_t last_seed, bool load) {
  WorldClassStatistics st;
  st.world_class = world_class;
  st.first_seed = first_seed;
  st.last_seed = last_seed;
  auto range = [](double& lo, double& hi, double v, bool first) {
    lo = first ? v : std::min(lo, v);
    hi = first ? v : std::max(hi, v);
  };
  st.min_pier = kInf;
  for (std::uint64_t seed = first_seed; seed <= last_seed; ++seed) {
    const GeneratedWorld g = GenerateWorld(seed, world_class);
    const WorldFeatures& f = g.features;
    const bool first = st.worlds == 0;
    ++st.worlds;
    if (load) {
      try {
        LoadWorldString(g.lua, g.world.name);
      } catch (const WorldError& e) {
        if (st.load_failures++ == 0) st.first_failure = e.what();
      }
    }
    st.rectangle += f.footprint == "rectangle";
    st.l_shape += f.footprint == "l_shape";
    st.u_shape += f.footprint == "u_shape";
    if (f.floors >= 1 && f.floors <= 3) ++st.floors[f.floors - 1];
    st.with_open += f.open > 0;
    st.with_flyable += f.flyable > 0;
    st.with_corner_flyable += f.corner_flyable > 0;
    st.with_beside_flyable += f.beside_flyable > 0;
    st.with_annex += f.annexes > 0;
    st.with_pillar += f.pillars > 0;
    st.with_interior_walls += f.doorways > 0;
    st.with_columns += f.columns > 0;
    st.with_furniture += f.furniture > 0;
    st.with_divided += f.divided > 0;
    st.with_obstacle_behind += f.obstacle_behind > 0;
    st.with_smoke_inside += f.smoke_inside;
    st.with_smoke_outside += f.smoke_outside;
    st.with_sun += f.sun;
    st.with_wind += f.wind;
    st.with_localisation += f.localisation;
    st.start_facing += f.start_facing;
    st.windows += f.windows;
    st.open += f.open;
    st.flyable += f.flyable;
    st.covered += f.covered;
    st.closed += f.closed;
    st.corner_windows += f.corner_windows;
    st.beside_windows += f.beside_windows;
    st.rooms += f.rooms;
    st.doorways += f.doorways;
    st.columns += f.columns;
    st.furniture += f.furniture;
    range(st.wall_thickness_min, st.wall_thickness_max, f.wall_thickness, first);
    range(st.floor_height_min, st.floor_height_max, f.floor_height, first);
    range(st.start_distance_min, st.start_distance_max, f.start_distance, first);
    for (std::size_t i = 0; i < g.windows.size(); ++i) {
      if (g.windows[i].divided) continue;
      range(st.window_width_min, st.window_width_max, g.windows[i].width, first && i == 0);
    }
    st.min_pier = std::min(st.min_pier, f.min_pier);
  }
  return st;
}

std::string FormatWorldClassStatistics(const std::vector<WorldClassStatistics>& stats) {
  std::ostringstream s;
  auto header = [&](std::initializer_list<const char*> cols) {
    s << "| class |";
    for (const char* c : cols) s << " " << c << " |";
    s << "\n|---|";
    for (std::size_t i = 0; i < cols.size(); ++i) s << "---|";
    s << "\n";
  };
  s << "Buildings (worlds with the feature; rooms, doorways, columns and furniture are totals):\n\n";
  header({"worlds", "load failures", "rect / L / U", "1 / 2 / 3 floors", "interior walls", "rooms", "doorways",
          "columns", "furniture", "annex / pillar"});
  for (const WorldClassStatistics& c : stats)
    s << "| " << c.world_class << " | " << c.worlds << " | " << c.load_failures << " | " << c.rectangle << " / " << c.l_shape
      << " / " << c.u_shape << " | " << c.floors[0] << " / " << c.floors[1] << " / " << c.floors[2] << " | "
      << c.with_interior_walls << " | " << c.rooms << " | " << c.doorways << " | " << c.columns << " | " << c.furniture << " | " << c.with_annex
      << " / " << c.with_pillar << " |\n";
  s << "\nWindows (totals, then worlds with at least one):\n\n";
  header({"windows", "open", "flyable", "covered", "closed", "at a corner", "beside structure", "with flyable",
          "corner flyable", "beside flyable", "divided", "obstacle behind"});
  for (const WorldClassStatistics& c : stats)
    s << "| " << c.world_class << " | " << c.windows << " | " << c.open << " | " << c.flyable << " | " << c.covered << " | "
      << c.closed << " | " << c.corner_windows << " | " << c.beside_windows << " | " << c.with_flyable << " | "
      << c.with_corner_flyable << " | " << c.with_beside_flyable << " | " << c.with_divided << " | "
      << c.with_obstacle_behind << " |\n";
  s << "\nConditions (worlds) and ranges seen [m]:\n\n";
  header({"smoke in / out", "sun", "wind / localisation", "start facing", "wall thickness", "window width",
          "floor height", "smallest pier", "start distance"});
  for (const WorldClassStatistics& c : stats)
    s << "| " << c.world_class << " | " << c.with_smoke_inside << " / " << c.with_smoke_outside << " | " << c.with_sun
      << " | " << c.with_wind << " / " << c.with_localisation << " | " << c.start_facing << " | "
      << Num(c.wall_thickness_min) << "-" << Num(c.wall_thickness_max) << " | " << Num(c.window_width_min) << "-"
      << Num(c.window_width_max) << " | " << Num(c.floor_height_min) << "-" << Num(c.floor_height_max) << " | "
      << Json(c.min_pier) << " | " << Num(c.start_distance_min) << "-" << Num(c.start_distance_max) << " |\n";
  for (const WorldClassStatistics& c : stats)
    if (c.load_failures) s << "\n" << c.world_class << ": first load failure: " << c.first_failure << "\n";
  return s.str();
}

}  // namespace uavm::sim
