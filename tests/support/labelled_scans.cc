// labelled_scans.cc — See labelled_scans.h. The facade is built in its own frame (outer
// face on y = 0, the building at y > 0, x along the facade), then the whole scene and the
// sensor are turned and moved by a random rigid transform, so no result depends on the
// facade lying along an axis.
#include "tests/support/labelled_scans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace uavm::testing {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kBeams = 1067;
constexpr double kRangeMin = 0.15;
constexpr double kRangeMax = 25.0;
constexpr double kBlackRange = 10.0;  // sensitivity mode: black surfaces seen to here
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Segment {
  Eigen::Vector2d a, b;
  bool black = false;
  bool outdoor = false;  // an outside surface: in the sun when the scene is sunlit
};

// Uniform and normal draws from the raw 64-bit engine only, so that the scans do not
// depend on a standard library's distributions.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed * 0x9E3779B97F4A7C15ull + 12345) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * (double(rng_() >> 11) * (1.0 / 9007199254740992.0));
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }
  double Normal() {
    const double u1 = std::max(Uniform(0.0, 1.0), 1e-300), u2 = Uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 rng_;
};

struct Facade {
  std::vector<Segment> segments;
  struct Opening {
    double x0, x1;
    OpeningState state;
    bool target;
  };
  std::vector<Opening> openings;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> solids;  // boxes (min, max) the sensor may not be in
  double t = 0.2, depth = 5.0, xl = 0.0, xr = 0.0;
};

void AddBox(Facade* f, Eigen::Vector2d lo, Eigen::Vector2d hi) {
  const Eigen::Vector2d c[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  for (int k = 0; k < 4; ++k) f->segments.push_back({c[k], c[(k + 1) % 4], false, true});
  f->solids.push_back({lo, hi});
}

// A wall face along y = y0 from x = a to b, cut by the openings.
void AddFace(Facade* f, double y0, double a, double b, bool outdoor) {
  double x = a;
  std::vector<Facade::Opening> ops = f->openings;
  std::sort(ops.begin(), ops.end(), [](auto& p, auto& q) { return p.x0 < q.x0; });
  for (const auto& o : ops) {
    if (o.x0 > x) f->segments.push_back({{x, y0}, {o.x0, y0}, false, outdoor});
    x = std::max(x, o.x1);
  }
  if (b > x) f->segments.push_back({{x, y0}, {b, y0}, false, outdoor});
}

OpeningState DrawState(Draw& d) {
  const double u = d.Uniform(0.0, 1.0);
  return u < 0.4 ? OpeningState::kOpen : (u < 0.7 ? OpeningState::kCovered : OpeningState::kClosed);
}

Facade BuildFacade(Draw& d, ScanCategory cat, double w, bool inside) {
  Facade f;
  f.t = d.Uniform(0.1, 0.5);
  // Rooms 3-8 m deep; 11-16 m where the sensor stands 10-15 m inside.
  f.depth = cat == ScanCategory::kFar && inside ? d.Uniform(11.0, 16.0) : d.Uniform(3.0, 8.0);
  OpeningState target_state = OpeningState::kOpen;
  if (cat == ScanCategory::kCovered) target_state = OpeningState::kCovered;
  if (cat == ScanCategory::kClosed) target_state = OpeningState::kClosed;
  f.openings.push_back({0.0, w, target_state, true});
  // Each side: the building's corner after a short pier (corner category, one side), or
  // piers and maybe a neighbour window of the same width (the a-priori width).
  const bool corner_left = d.Chance(0.5);
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    double edge = left ? 0.0 : w;
    const double dir = left ? -1.0 : 1.0;
    if (cat == ScanCategory::kCorner && left == corner_left) {
      // The side wall is as thick as the facade: a pier shorter than that (plus 0.1 m)
      // would put the side wall's inner face inside the opening, a building that cannot
      // exist (and whose jamb is nowhere from inside).
      edge += dir * std::max(d.Uniform(0.3, 0.8), f.t + 0.1);
    } else {
      // Wide piers at grazing incidence, so that a room holds a view that oblique from inside.
      const double pier = cat == ScanCategory::kGrazing ? d.Uniform(3.0, 7.0) : d.Uniform(1.0, 3.0);
      edge += dir * pier;
      if (d.Chance(0.5)) {
        const double a = edge, b = edge + dir * w;
        f.openings.push_back({std::min(a, b), std::max(a, b), DrawState(d), false});
        edge = b + dir * d.Uniform(1.0, 3.0);
      }
    }
    (left ? f.xl : f.xr) = edge;
  }
  const double t = f.t, back = t + f.depth;
  AddFace(&f, 0.0, f.xl, f.xr, true);            // outer face
  AddFace(&f, t, f.xl + t, f.xr - t, false);     // inner face
  for (const auto& o : f.openings) {             // reveals, and what closes the opening
    for (double x : {o.x0, o.x1}) f.segments.push_back({{x, 0.0}, {x, t}, false, true});
    if (o.state == OpeningState::kCovered) {
      const double y = std::min(0.05, 0.5 * t);
      f.segments.push_back({{o.x0, y}, {o.x1, y}, true, true});
    } else if (o.state == OpeningState::kClosed) {
      const double y = std::min(0.15, t - 0.02);
      f.segments.push_back({{o.x0, y}, {o.x1, y}, false, true});
    }
  }
  // Side walls (outer and inner faces) and the back wall.
  f.segments.push_back({{f.xl, 0.0}, {f.xl, back + t}, false, true});
  f.segments.push_back({{f.xr, 0.0}, {f.xr, back + t}, false, true});
  f.segments.push_back({{f.xl + t, t}, {f.xl + t, back}, false, false});
  f.segments.push_back({{f.xr - t, t}, {f.xr - t, back}, false, false});
  f.segments.push_back({{f.xl + t, back}, {f.xr - t, back}, false, false});
  f.segments.push_back({{f.xl, back + t}, {f.xr, back + t}, false, true});
  f.solids.push_back({{f.xl, 0.0}, {f.xr, back + t}});
  if (cat == ScanCategory::kBesideWall) {
    // A fin wall out of the facade, or a pillar in front of it, 0.3-1.0 m from a jamb.
    const bool left = d.Chance(0.5);
    const double gap = d.Uniform(0.3, 1.0);
    const double x = left ? -gap : w + gap;
    if (d.Chance(0.5)) {
      const double len = d.Uniform(1.0, 3.0), th = 0.2;
      AddBox(&f, {left ? x - th : x, -len}, {left ? x : x + th, 0.0});
    } else {
      const double s = d.Uniform(0.3, 0.6), y = -d.Uniform(0.3, 1.5);
      AddBox(&f, {left ? x - s : x, y - s}, {left ? x : x + s, y});
    }
  }
  return f;
}

bool InsideSolid(const Facade& f, const Eigen::Vector2d& p, bool room_ok) {
  for (std::size_t k = 0; k < f.solids.size(); ++k) {
    const auto& [lo, hi] = f.solids[k];
    const double m = 0.4;  // the UAV's body
    const bool in = p.x() > lo.x() - m && p.x() < hi.x() + m && p.y() > lo.y() - m && p.y() < hi.y() + m;
    if (in && !(room_ok && k == 0)) return true;
  }
  return false;
}

// Distance along the ray to the segment, or +inf.
double Intersect(const Eigen::Vector2d& o, const Eigen::Vector2d& dir, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double den = dir.x() * e.y() - dir.y() * e.x();
  if (std::abs(den) < 1e-12) return kInf;
  const Eigen::Vector2d q = s.a - o;
  const double t = (q.x() * e.y() - q.y() * e.x()) / den;
  const double u = (q.x() * dir.y() - q.y() * dir.x()) / den;
  return (t > 1e-9 && u >= 0.0 && u <= 1.0) ? t : kInf;
}

struct Hit {
  double distance = kInf;
  const Segment* segment = nullptr;
};

Hit Cast(const std::vector<Segment>& segs, const Eigen::Vector2d& o, const Eigen::Vector2d& dir) {
  Hit h;
  for (const Segment& s : segs) {
    const double t = Intersect(o, dir, s);
    if (t < h.distance) h = {t, &s};
  }
  return h;
}

}  // namespace

const char* ToString(ScanCategory c) {
  switch (c) {
    case ScanCategory::kClean: return "clean";
    case ScanCategory::kCorner: return "corner";
    case ScanCategory::kBesideWall: return "beside wall/pillar";
    case ScanCategory::kGrazing: return "incidence 60-70 deg";
    case ScanCategory::kFar: return "range 10-15 m";
    case ScanCategory::kCovered: return "covered";
    case ScanCategory::kClosed: return "closed";
  }
  return "?";
}

const char* ToString(ScanMode m) { return m == ScanMode::kStability ? "stability" : "sensitivity"; }

LabelledScan GenerateLabelledScan(std::uint64_t seed, ScanCategory cat, ScanMode mode, bool inside) {
  Draw d(seed * 131 + static_cast<int>(cat) * 17 + static_cast<int>(mode) * 7 + (inside ? 3 : 0));
  LabelledScan out;
  out.seed = seed;
  out.category = cat;
  out.mode = mode;
  out.inside = inside;
  out.sunlit = !inside && d.Chance(0.5);
  const double w = d.Uniform(1.0, 2.6);
  out.window_width = w;
  Facade f = BuildFacade(d, cat, w, inside);
  const Eigen::Vector2d centre(0.5 * w, 0.0);
  // The sensor: outside in front of the target window, or in the room behind it.
  Eigen::Vector2d p = centre;
  out.valid = false;
  for (int attempt = 0; attempt < 200 && !out.valid; ++attempt) {
    if (!inside) {
      const double r = cat == ScanCategory::kFar ? d.Uniform(10.0, 15.0) : d.Uniform(3.0, 10.0);
      const double inc = cat == ScanCategory::kGrazing ? d.Uniform(60.0, 70.0) : d.Uniform(0.0, 45.0);
      const double a = (d.Chance(0.5) ? 1.0 : -1.0) * inc * kPi / 180.0;
      p = centre + r * Eigen::Vector2d(std::sin(a), -std::cos(a));
      out.valid = !InsideSolid(f, p, false);
    } else {
      // In the room, the same ranges and incidences seen from the inner face.
      const double back = f.t + f.depth;
      const double r = cat == ScanCategory::kFar ? d.Uniform(10.0, 15.0) : d.Uniform(2.0, 8.0);
      const double inc = cat == ScanCategory::kGrazing ? d.Uniform(60.0, 70.0) : d.Uniform(0.0, 45.0);
      const double a = (d.Chance(0.5) ? 1.0 : -1.0) * inc * kPi / 180.0;
      p = {centre.x() + r * std::sin(a), f.t + r * std::cos(a)};
      const double x = p.x(), y = p.y();
      const bool in_room = x > f.xl + f.t + 0.4 && x < f.xr - f.t - 0.4 && y < back - 0.4;
      out.valid = in_room && !InsideSolid(f, p, true);
    }
  }
  const Eigen::Vector2d face(centre.x(), inside ? f.t : 0.0);  // the face seen
  out.range = (p - face).norm();
  out.incidence = std::acos(std::min(1.0, std::abs(p.y() - face.y()) / std::max(out.range, 1e-9)));
  // A random rigid transform of the whole scene.
  const double phi = d.Uniform(-kPi, kPi);
  const Eigen::Vector2d shift(d.Uniform(-50.0, 50.0), d.Uniform(-50.0, 50.0));
  Eigen::Matrix2d rot;
  rot << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
  auto world = [&](const Eigen::Vector2d& v) -> Eigen::Vector2d { return rot * v + shift; };
  for (Segment& s : f.segments) s = {world(s.a), world(s.b), s.black, s.outdoor};
  const Eigen::Vector2d pw = world(p);
  out.uav.position = {pw.x(), pw.y(), 1.5};
  out.uav.yaw = d.Uniform(-kPi, kPi);
  // Truth, with the jambs' visibility (the corner on the face towards the sensor).
  for (const auto& o : f.openings) {
    TruthOpening t;
    t.centre = world({0.5 * (o.x0 + o.x1), 0.0});
    t.width = o.x1 - o.x0;
    t.state = o.state;
    t.target = o.target;
    const double yface = inside ? f.t : 0.0;
    const Eigen::Vector2d to_centre = Eigen::Vector2d(0.5 * (o.x0 + o.x1), yface) - p;
    t.range = to_centre.norm();
    t.incidence = std::acos(std::min(1.0, std::abs(to_centre.y()) / std::max(t.range, 1e-9)));
    t.edges_visible = true;
    for (double x : {o.x0, o.x1}) {
      const Eigen::Vector2d jamb = world({x, yface});
      const Eigen::Vector2d v = jamb - pw;
      const Hit h = Cast(f.segments, pw, v.normalized());
      t.edges_visible = t.edges_visible && h.distance > v.norm() - 0.05 && v.norm() < kRangeMax;
    }
    out.openings.push_back(t);
  }
  // The scan, in the UAV frame from -pi, counter-clockwise.
  LaserScan& scan = out.scan;
  scan.angle_min = -kPi;
  scan.angle_increment = 2.0 * kPi / kBeams;
  scan.range_min = kRangeMin;
  scan.range_max = kRangeMax;
  scan.ranges.assign(kBeams, kInf);
  std::vector<double> truth(kBeams, kInf);
  for (int i = 0; i < kBeams; ++i) {
    const double a = out.uav.yaw + scan.angle_min + scan.angle_increment * i;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const Hit h = Cast(f.segments, pw, dir);
    if (!h.segment || h.distance > kRangeMax) continue;
    const Segment& s = *h.segment;
    const bool seen = s.black ? (mode == ScanMode::kSensitivity && h.distance <= kBlackRange)
                              : !(mode == ScanMode::kSensitivity && out.sunlit && s.outdoor);
    if (!seen) continue;
    const Eigen::Vector2d e = (s.b - s.a).normalized();
    const double grazing = std::abs(dir.dot(e));  // cos of the angle to the surface = sin(incidence)
    if (grazing > std::sin(80.0 * kPi / 180.0) && d.Chance(0.5)) continue;
    truth[i] = h.distance;
  }
  // What each opening shows behind it.
  for (std::size_t k = 0; k < f.openings.size(); ++k) {
    const double yface = inside ? f.t : 0.0;
    const Segment line{world({f.openings[k].x0, yface}), world({f.openings[k].x1, yface}), false, false};
    int crossing = 0, behind = 0;
    for (int i = 0; i < kBeams; ++i) {
      const double a = out.uav.yaw + scan.angle_min + scan.angle_increment * i;
      const double at = Intersect(pw, {std::cos(a), std::sin(a)}, line);
      if (!std::isfinite(at)) continue;
      ++crossing;
      behind += truth[i] > at + 0.3 ? 1 : 0;
    }
    out.openings[k].seen_behind = crossing ? double(behind) / crossing : 0.0;
  }
  for (int i = 0; i < kBeams; ++i) {
    double r = truth[i];
    if (!std::isfinite(r) || d.Chance(0.01)) continue;
    const double next = truth[(i + 1) % kBeams];
    if (std::isfinite(next) && std::abs(next - r) > 0.5 && d.Chance(0.15))
      r += d.Uniform(0.0, 1.0) * (next - r);  // a mixed pixel at a depth jump
    r += (0.005 + 0.003 * r) * d.Normal();
    scan.ranges[i] = std::max(r, kRangeMin + 1e-3);
  }
  return out;
}

}  // namespace uavm::testing
