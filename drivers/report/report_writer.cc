// report_writer.cc — The mission report's plots and page (see report_writer.h).
#include "drivers/report/report_writer.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>

#include "drivers/report/svg.h"

namespace uavm::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// Mission states: no green (open windows, the start), no red (estimates, the end,
// collisions), no grey (walls): a state's colour is never read as one of those.
const char* const kStateColors[] = {"#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                    "#bcbd22", "#393b79", "#e7ba52", "#7b4173", "#6b6ecf", "#bd9e39",
                                    "#ce6dbd", "#8c6d31", "#5254a3", "#a55194"};
constexpr int kStateColorCount = sizeof kStateColors / sizeof kStateColors[0];
const char* StateColor(int i) { return kStateColors[((i % kStateColorCount) + kStateColorCount) % kStateColorCount]; }

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  void Add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool Empty() const { return !(x1 >= x0); }
  bool Contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  void Grow(double m) { x0 -= m, x1 += m, y0 -= m, y1 += m; }
};

std::vector<Eigen::Vector2d> Corners(const MapBox& b) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < 4; ++k) {
    const double u = (k == 0 || k == 3 ? -0.5 : 0.5) * b.size.x(), v = (k < 2 ? -0.5 : 0.5) * b.size.y();
    out.push_back(b.center + Eigen::Vector2d(c * u - s * v, s * u + c * v));
  }
  return out;
}

std::string PolygonPoints(const Plot& p, const std::vector<Eigen::Vector2d>& pts) {
  std::string s;
  for (const auto& q : pts) s += Fmt("%.1f", p.X(q.x())) + "," + Fmt("%.1f", p.Y(q.y())) + " ";
  return s;
}

// Angle `a` moved by multiples of pi to lie within pi/2 of `ref` (a window's normal may
// point either way), in degrees.
double AlignDeg(double a, double ref) {
  double d = std::remainder(a - ref, kPi);
  return (ref + d) * 180.0 / kPi;
}

const char* WindowColor(const std::string& state) {
  if (state == "open") return "#2ca02c";
  if (state == "covered") return "#111111";
  return "#8b0000";
}

// The altitudes flown, widened by a metre: what the map shows of a building of several
// floors (windows, obstacles and smoke of the floors flown; walls always).
std::pair<double, double> FlownAltitudes(const FlightRecord& r) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : r.path) lo = std::min(lo, s.truth.z()), hi = std::max(hi, s.truth.z());
  if (!(hi >= lo)) return {-1e9, 1e9};
  return {lo - 1.0, hi + 1.0};
}

// [m] from a wall or obstacle of the map: a LiDAR return farther than this hit something
// the map does not have as a wall — the ground or a floor slab under the tilted scan, mostly.
constexpr double kReturnOnWall = 0.35;

double DistanceToBox(const MapBox& b, double x, double y) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw), dx = x - b.center.x(), dy = y - b.center.y();
  const double u = std::abs(c * dx + s * dy) - 0.5 * b.size.x(), v = std::abs(-s * dx + c * dy) - 0.5 * b.size.y();
  return std::hypot(std::max(0.0, u), std::max(0.0, v));
}

bool OnAWall(const FlightRecord& r, double x, double y) {
  for (const MapBox& b : r.walls)
    if (DistanceToBox(b, x, y) < kReturnOnWall) return true;
  for (const MapBox& b : r.obstacles)
    if (DistanceToBox(b, x, y) < kReturnOnWall) return true;
  return false;
}

// The exploration's map as the mission logged it, a faint layer: each row's runs of free
// and of occupied characters as one rectangle each (a few hundred for a floor).
constexpr const char* kMapFree = "#d9cdea";
constexpr const char* kMapOccupied = "#8c6bb1";
void DrawLoggedMap(const LoggedMap& m, const Plot& p, SvgCanvas* c) {
  c->Raw("<g class=\"exploration-map\" fill-opacity=\"0.55\">");
  for (int row = 0; row < static_cast<int>(m.rows.size()); ++row) {
    const std::string& line = m.rows[static_cast<std::size_t>(row)];
    const double y_lo = m.y0 + (m.height - 1 - row) * m.cell, y_hi = y_lo + m.cell;
    std::size_t i = 0;
    while (i < line.size()) {
      const char ch = line[i];
      std::size_t j = i;
      while (j < line.size() && line[j] == ch) ++j;
      if (ch == '.' || ch == '#') {
        const double x_lo = m.x0 + static_cast<double>(i) * m.cell, x_hi = m.x0 + static_cast<double>(j) * m.cell;
        c->Rect(p.X(x_lo), p.Y(y_hi), p.X(x_hi) - p.X(x_lo), p.Y(y_lo) - p.Y(y_hi),
                std::string("fill=\"") + (ch == '.' ? kMapFree : kMapOccupied) + "\" stroke=\"none\"");
      }
      i = j;
    }
  }
  c->Raw("</g>");
}

// The top-down map over `ext` (data metres).
std::string MapSvg(const FlightRecord& r, Extent ext, const std::string& title) {
  const auto [z_lo, z_hi] = FlownAltitudes(r);
  auto flown = [&](double z0, double z1) { return z1 >= z_lo && z0 <= z_hi; };
  const double data_w = 820;
  const double aspect = (ext.y1 - ext.y0) / std::max(1e-9, ext.x1 - ext.x0);
  const double data_h = std::clamp(data_w * aspect, 260.0, 820.0);
  SvgCanvas c(data_w + 110, data_h + 190);
  Plot p(&c, 80, 36, data_w, data_h, {ext.x0, ext.x1, "x (east) [m]"}, {ext.y0, ext.y1, "y (north) [m]"}, true);
  Extent view{p.x_axis().lo, p.x_axis().hi, p.y_axis().lo, p.y_axis().hi};
  p.Axes(title);
  c.Raw("<clipPath id=\"area\"><rect x=\"80\" y=\"36\" width=\"" + Fmt("%.1f", data_w) + "\" height=\"" +
        Fmt("%.1f", data_h) + "\"/></clipPath><g clip-path=\"url(#area)\">");
  for (const MapBox& b : r.smoke)
    if (flown(b.z_min, b.z_max)) c.Polygon(PolygonPoints(p, Corners(b)), "fill=\"#b08d57\" fill-opacity=\"0.22\" stroke=\"#b08d57\" stroke-dasharray=\"5,4\"");
  for (const MapBox& b : r.smoke)
    if (flown(b.z_min, b.z_max)) p.AddLegend("smoke", "#b08d57", "band");
  // What the mission built, under everything the truth has.
  if (r.exploration_map.width > 0) {
    DrawLoggedMap(r.exploration_map, p, &c);
    p.AddLegend("mission's map: free (its frame)", kMapFree, "block");
    p.AddLegend("mission's map: occupied", kMapOccupied, "block");
  }
  // LiDAR returns under the walls, so that the walls stay readable. With a map, those
  // off every wall and obstacle (ground and slab hits of the tilted scan) are drawn
  // faint: they are no walls.
  std::vector<double> rx, ry, sx, sy;
  const bool classify = !r.walls.empty();
  for (const auto& q : r.returns) {
    if (!view.Contains(q.x(), q.y())) continue;
    if (!classify || OnAWall(r, q.x(), q.y())) rx.push_back(q.x()), ry.push_back(q.y());
    else sx.push_back(q.x()), sy.push_back(q.y());
  }
  p.Points(sx, sy, "#c9d7e3", "LiDAR returns off the walls (ground, slabs)", 0.5, 30000);
  p.Points(rx, ry, "#5b9bd5", classify ? "LiDAR returns on walls and obstacles" : "LiDAR returns", 0.7, 60000);
  for (const MapBox& b : r.walls) c.Polygon(PolygonPoints(p, Corners(b)), "fill=\"#a0a0a0\" stroke=\"#707070\" stroke-width=\"0.5\"");
  if (!r.walls.empty()) p.AddLegend("walls", "#a0a0a0", "block");
  for (const MapBox& b : r.obstacles) {
    if (!flown(b.z_min, b.z_max)) continue;
    c.Polygon(PolygonPoints(p, Corners(b)), "fill=\"#505050\" fill-opacity=\"0.7\" stroke=\"#303030\"");
    p.AddLegend("obstacles", "#505050", "block");
  }
  // Openings across their walls; the open ones last, on top of covers on other floors.
  for (int pass = 0; pass < 2; ++pass) {
    for (const MapWindow& w : r.windows) {
      if ((w.state == "open") != (pass == 1) || !flown(w.center.z() - 0.5 * w.height, w.center.z() + 0.5 * w.height)) continue;
      const Eigen::Vector2d d(-std::sin(w.yaw), std::cos(w.yaw));
      const Eigen::Vector2d a = w.center.head<2>() - 0.5 * w.width * d, b = w.center.head<2>() + 0.5 * w.width * d;
      c.Line(p.X(a.x()), p.Y(a.y()), p.X(b.x()), p.Y(b.y()),
             std::string("stroke=\"") + WindowColor(w.state) + "\" stroke-width=\"5\" stroke-linecap=\"butt\"");
      p.AddLegend(w.state + " window (truth)", WindowColor(w.state), "line");
    }
  }
  // The path, one polyline per run of a mission state; an hour's flight (36 000 samples)
  // is thinned to about 8000 points in all, keeping each run's first and last.
  const std::size_t stride = std::max<std::size_t>(1, r.path.size() / 8000);
  std::size_t i = 0;
  while (i < r.path.size()) {
    std::size_t j = i;
    while (j + 1 < r.path.size() && r.path[j + 1].state == r.path[i].state) ++j;
    std::vector<double> xs, ys;
    const std::size_t end = std::min(j + 1, r.path.size() - 1);
    for (std::size_t k = i; k <= end; k = (k == end ? end + 1 : std::min(end, k + stride)))
      xs.push_back(r.path[k].truth.x()), ys.push_back(r.path[k].truth.y());
    const int s = r.path[i].state;
    p.Series(xs, ys, StateColor(s), s >= 0 && s < static_cast<int>(r.states.size()) ? "path: " + r.states[s] : "path", 2.0, "", 2000);
    i = j + 1;
  }
  if (!r.path.empty()) {
    // The markers are in the legend; their labels only where they cannot overlap.
    const auto& a = r.path.front().truth;
    const auto& b = r.path.back().truth;
    const double ax = p.X(a.x()), ay = p.Y(a.y()), bx = p.X(b.x()), by = p.Y(b.y());
    c.Circle(ax, ay, 6, "fill=\"#2ca02c\" stroke=\"black\"");
    c.Rect(bx - 5, by - 5, 10, 10, "fill=\"#d62728\" stroke=\"black\"");
    p.AddLegend("start", "#2ca02c", "circle");
    p.AddLegend("end", "#d62728", "square");
    constexpr double kLabelRoom = 60;  // [px] a label's length and height, with margin
    if (std::hypot(ax - bx, ay - by) > kLabelRoom) {
      c.Text(ax + 8, ay - 8, "start", "font-size:12px");
      c.Text(bx - 8, by + 16, "end", "font-size:12px;text-anchor:end");
    }
  }
  for (const Event& e : r.events) {
    if (e.kind != "collision") continue;
    const double x = p.X(e.where.x()), y = p.Y(e.where.y());
    c.Line(x - 7, y - 7, x + 7, y + 7, "stroke=\"#d62728\" stroke-width=\"3\"");
    c.Line(x - 7, y + 7, x + 7, y - 7, "stroke=\"#d62728\" stroke-width=\"3\"");
    p.AddLegend("collision", "#d62728", "line");
  }
  // The final estimates: their width across the normal, 3-sigma ellipse of the centre.
  for (const FinalEstimate& e : r.final_estimates) {
    const Eigen::Vector2d ctr(e.x[0], e.x[1]);
    if (!view.Contains(ctr.x(), ctr.y())) continue;
    const Eigen::Vector2d d(-std::sin(e.x[3]), std::cos(e.x[3]));
    const Eigen::Vector2d a = ctr - 0.5 * e.x[4] * d, b = ctr + 0.5 * e.x[4] * d;
    const std::string color = e.safe ? "#d62728" : "#ff9896";
    c.Line(p.X(a.x()), p.Y(a.y()), p.X(b.x()), p.Y(b.y()),
           "stroke=\"" + color + "\" stroke-width=\"" + (e.best ? "3" : "1.5") + "\"" + (e.safe ? "" : " stroke-dasharray=\"3,2\""));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(e.p_xy);
    const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0.0);
    const Eigen::Vector2d v0 = es.eigenvectors().col(1);
    const double rx3 = std::max(1.5, 3.0 * std::sqrt(ev.y()) * p.scale_x()), ry3 = std::max(1.5, 3.0 * std::sqrt(ev.x()) * p.scale_x());
    const double ang = -std::atan2(v0.y(), v0.x()) * 180.0 / kPi;
    c.Raw("<ellipse cx=\"" + Fmt("%.1f", p.X(ctr.x())) + "\" cy=\"" + Fmt("%.1f", p.Y(ctr.y())) + "\" rx=\"" + Fmt("%.2f", rx3) +
          "\" ry=\"" + Fmt("%.2f", ry3) + "\" transform=\"rotate(" + Fmt("%.1f", ang) + " " + Fmt("%.1f", p.X(ctr.x())) + " " +
          Fmt("%.1f", p.Y(ctr.y())) + ")\" fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.2\"/>");
    c.Text(p.X(ctr.x()) + 6, p.Y(ctr.y()) - 6, "#" + std::to_string(e.id) + (e.best ? " best" : ""), "font-size:11px;fill:" + color);
    p.AddLegend(e.safe ? "estimate (safe), 3-sigma" : "estimate (not safe)", color, e.safe ? "line" : "dashed");
  }
  c.Raw("</g>");
  p.Legend(true);
  return c.str();
}

Extent WorldExtent(const FlightRecord& r) {
  Extent e;
  for (const auto& b : r.walls)
    for (const auto& q : Corners(b)) e.Add(q.x(), q.y());
  for (const auto& s : r.path) e.Add(s.truth.x(), s.truth.y());
  if (e.Empty()) e = {-10, 10, -10, 10};
  e.Grow(2.0);
  return e;
}

std::string NoData(const std::string& title, const std::string& why) {
  SvgCanvas c(900, 120);
  c.Text(20, 40, title, "font-size:15px;font-weight:bold");
  c.Text(20, 75, why, "font-size:13px;fill:#555");
  return c.str();
}

std::string EstimatesSvg(const FlightRecord& r, const UsedWindow& used) {
  const int id = used.estimate;
  std::vector<const EstimateSample*> es;
  for (const auto& s : r.estimates)
    if (s.id == id) es.push_back(&s);
  if (id < 0 || es.empty()) return NoData("Window estimate", "No samples of estimate #" + std::to_string(id) + ".");
  const MapWindow* truth = used.window >= 0 && used.window < static_cast<int>(r.windows.size()) ? &r.windows[used.window] : nullptr;
  const auto& last = es.back()->x;
  // Detections near the estimate's final centre.
  std::vector<const DetectionSample*> ds;
  for (const auto& d : r.detections)
    if (std::hypot(d.cx - last[0], d.cy - last[1]) < 1.5) ds.push_back(&d);
  const double t0 = es.front()->t, t1 = es.back()->t;
  const double pw = 390, ph = 150;
  SvgCanvas c(2 * (pw + 110), 3 * (ph + 80) + 60);
  const char* names[6] = {"c_x [m]", "c_y [m]", "c_z [m]", "phi [deg]", "width [m]", "height [m]"};
  const double truth_v[6] = {truth ? truth->center.x() : kNaN, truth ? truth->center.y() : kNaN, truth ? truth->center.z() : kNaN,
                             truth ? truth->yaw : kNaN, truth ? truth->width : kNaN, truth ? truth->height : kNaN};
  const double ref_phi = truth ? truth->yaw : last[3];
  for (int k = 0; k < 6; ++k) {
    std::vector<double> t, v, lo, hi;
    for (const auto* s : es) {
      const double sd = 2.0 * std::sqrt(std::max(0.0, s->var[k])) * (k == 3 ? 180.0 / kPi : 1.0);
      const double val = k == 3 ? AlignDeg(s->x[3], ref_phi) : s->x[k];
      t.push_back(s->t), v.push_back(val), lo.push_back(val - sd), hi.push_back(val + sd);
    }
    std::vector<double> lt, lv, dt, dv;
    for (const auto* d : ds) {
      double val = kNaN;
      switch (k) {
        case 0: val = d->cx; break;
        case 1: val = d->cy; break;
        case 2: val = d->has_z ? d->cz : kNaN; break;
        case 3: val = AlignDeg(d->phi, ref_phi); break;
        case 4: val = d->w; break;
        case 5: val = d->has_h ? d->h : kNaN; break;
      }
      if (!std::isfinite(val) || d->t < t0 - 1 || d->t > t1 + 1) continue;
      (d->source == DetectionSample::kLidar ? lt : dt).push_back(d->t);
      (d->source == DetectionSample::kLidar ? lv : dv).push_back(val);
    }
    // The y range: the estimate and the truth, with room for the band; detections that
    // fall far outside are clipped rather than squashing the estimate flat.
    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (std::size_t i = v.size() / 10; i < v.size(); ++i) y0 = std::min(y0, v[i]), y1 = std::max(y1, v[i]);
    const double tv = k == 3 ? truth_v[3] * 180.0 / kPi : truth_v[k];
    if (std::isfinite(tv)) y0 = std::min(y0, tv), y1 = std::max(y1, tv);
    const double pad = std::max((y1 - y0) * 0.6, k == 3 ? 2.0 : 0.05);
    const double left = 80 + (k % 2) * (pw + 110), top = 40 + (k / 2) * (ph + 80);
    Plot p(&c, left, top, pw, ph, {t0, t1, "t [s]"}, {y0 - pad, y1 + pad, names[k]});
    p.Axes(std::string(names[k]).substr(0, std::string(names[k]).find(' ')) + " of estimate #" + std::to_string(id));
    c.Raw("<clipPath id=\"e" + std::to_string(k) + "\"><rect x=\"" + Fmt("%.1f", left) + "\" y=\"" + Fmt("%.1f", top) +
          "\" width=\"" + Fmt("%.1f", pw) + "\" height=\"" + Fmt("%.1f", ph) + "\"/></clipPath><g clip-path=\"url(#e" +
          std::to_string(k) + ")\">");
    p.Band(t, lo, hi, "#1f77b4", "2-sigma");
    p.Points(lt, lv, "#ff7f0e", "LiDAR detections", 1.6);
    p.Points(dt, dv, "#9467bd", "depth detections", 1.6);
    if (std::isfinite(tv)) p.Series({t0, t1}, {tv, tv}, "#000000", "truth", 1.2, "5,4");
    p.Series(t, v, "#1f77b4", "estimate", 1.8);
    c.Raw("</g>");
    if (k == 1) p.Legend();
  }
  return c.str();
}

std::string ValidEdgesSvg(const FlightRecord& r) {
  double t1 = r.path.empty() ? 1.0 : r.path.back().t;
  // A flight without depth detections (LiDAR only) gets the LiDAR row alone.
  const bool depth = std::any_of(r.detections.begin(), r.detections.end(),
                                 [](const DetectionSample& d) { return d.source == DetectionSample::kDepth; });
  const int n_rows = depth ? 5 : 1;
  SvgCanvas c(920, 100 + 30.0 * n_rows);
  Plot p(&c, 110, 36, 770, 30.0 * n_rows, {0.0, t1, "t [s]"}, {0.0, static_cast<double>(n_rows), "", false});
  p.Axes(depth ? "Detections over time: depth edges seen, LiDAR pairs" : "LiDAR detections over time (no depth camera)");
  const char* rows[5] = {"LiDAR pair", "depth bottom", "depth right", "depth left", "depth top"};
  for (int k = 0; k < n_rows; ++k) {
    c.Text(104, p.Y(k + 0.5) + 4, rows[k], "font-size:12px;text-anchor:end");
    std::string path;
    int last_px = -1;  // one mark per pixel column: an hour has 50 000 detections
    for (const auto& d : r.detections) {
      const bool mark = k == 0 ? d.source == DetectionSample::kLidar : (d.source == DetectionSample::kDepth && d.valid[4 - k]);
      if (!mark) continue;
      const double x = p.X(d.t);
      if (static_cast<int>(x) == last_px) continue;
      last_px = static_cast<int>(x);
      path += "M" + Fmt("%.1f", x) + " " + Fmt("%.1f", p.Y(k + 0.85)) + "V" + Fmt("%.1f", p.Y(k + 0.15));
    }
    if (!path.empty()) c.Raw("<path d=\"" + path + "\" stroke=\"" + (k == 0 ? "#ff7f0e" : "#9467bd") + "\" stroke-width=\"1\"/>");
  }
  return c.str();
}

std::string AltitudeSvg(const FlightRecord& r) {
  if (r.altitude.empty()) return NoData("Altitude", "No rangefinder readings were recorded.");
  std::vector<double> t, lower, upper, out, truth;
  double y1 = 0;
  for (const auto& a : r.altitude) {
    t.push_back(a.t), lower.push_back(a.lower), upper.push_back(a.upper), out.push_back(a.output), truth.push_back(a.truth);
    for (double v : {a.lower, a.output, a.truth})
      if (std::isfinite(v)) y1 = std::max(y1, v);
  }
  for (double v : upper)  // the ceiling, when it is not far above
    if (std::isfinite(v) && v < 1.6 * y1) y1 = std::max(y1, v);
  SvgCanvas c(920, 390);
  Plot p(&c, 80, 36, 800, 260, {t.front(), t.back(), "t [s]"}, {0.0, y1 * 1.1 + 0.1, "height [m]"});
  p.Axes("Altitude: rangefinders and the altitude filter");
  p.Series(t, upper, "#aec7e8", "upper rangefinder (distance to ceiling)", 1.0);
  p.Series(t, lower, "#8c8c8c", "lower rangefinder", 1.0);
  p.Series(t, truth, "#000000", "true altitude", 1.2, "5,4");
  p.Series(t, out, "#1f77b4", "altitude filter output", 2.0);
  for (const Event& e : r.events)
    if (e.kind == "passage") p.VerticalLine(e.t, "#2ca02c", "window passage");
  p.Legend(true);
  return c.str();
}

std::string TimelineSvg(const FlightRecord& r) {
  const double t1 = r.path.empty() ? 1.0 : r.path.back().t;
  SvgCanvas c(920, 150 + 18.0 * (r.states.size() + 8));
  Plot p(&c, 110, 36, 770, 90, {0.0, t1, "t [s]"}, {0.0, 3.0, "", false});
  p.Axes("Mission state, LiDAR mode, events");
  c.Text(104, p.Y(2.5) + 4, "mission", "font-size:12px;text-anchor:end");
  c.Text(104, p.Y(1.5) + 4, "LiDAR mode", "font-size:12px;text-anchor:end");
  c.Text(104, p.Y(0.5) + 4, "events", "font-size:12px;text-anchor:end");
  std::size_t i = 0;
  while (i < r.path.size()) {
    std::size_t j = i;
    while (j + 1 < r.path.size() && r.path[j + 1].state == r.path[i].state) ++j;
    const double a = r.path[i].t, b = j + 1 < r.path.size() ? r.path[j + 1].t : r.path[j].t;
    const int s = r.path[i].state;
    c.Rect(p.X(a), p.Y(2.9), p.X(b) - p.X(a), p.Y(2.1) - p.Y(2.9), std::string("fill=\"") + StateColor(s) + "\"");
    p.AddLegend(s >= 0 && s < static_cast<int>(r.states.size()) ? r.states[s] : "?", StateColor(s), "block");
    i = j + 1;
  }
  for (std::size_t k = 0; k < r.lidar_mode.size(); ++k) {
    const double a = r.lidar_mode[k].first, b = k + 1 < r.lidar_mode.size() ? r.lidar_mode[k + 1].first : t1;
    const bool indoor = r.lidar_mode[k].second == "sensitivity";
    c.Rect(p.X(a), p.Y(1.9), p.X(b) - p.X(a), p.Y(1.1) - p.Y(1.9), std::string("fill=\"") + (indoor ? "#6baed6" : "#fdae6b") + "\"");
    p.AddLegend(indoor ? "LiDAR sensitivity (indoor)" : "LiDAR stability (outdoor)", indoor ? "#6baed6" : "#fdae6b", "block");
  }
  const std::map<std::string, std::string> colors = {{"error", "#d62728"}, {"collision", "#000000"}, {"refused", "#e377c2"},
                                                     {"fault", "#8c564b"}, {"warning", "#bcbd22"},
                                                     {"cut", "#ff7f0e"},   {"reload", "#17becf"},    {"passage", "#2ca02c"},
                                                     {"finish", "#444444"}, {"operator", "#a55194"}};
  for (const Event& e : r.events) {
    const auto it = colors.find(e.kind);
    if (it == colors.end()) continue;
    c.Line(p.X(e.t), p.Y(0.9), p.X(e.t), p.Y(0.1), "stroke=\"" + it->second + "\" stroke-width=\"1.5\"");
    p.AddLegend(e.kind, it->second, "line");
  }
  p.Legend(true);
  return c.str();
}

// The SVG with its element ids (clip paths) prefixed: several inlined in one page must not
// share an id, or every url(#id) resolves to the first.
std::string Prefixed(std::string svg, const std::string& prefix) {
  for (const std::string& key : {std::string("id=\""), std::string("url(#")}) {
    for (std::size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + key.size() + prefix.size()))
      svg.insert(at + key.size(), prefix);
  }
  return svg;
}

bool WriteFile(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path);
  f << text;
  if (!f) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

std::string CsvNumber(double v, const char* f = "%.3f") { return std::isfinite(v) ? Fmt(f, v) : std::string(); }

// A text field for the CSV: quoted, inner quotes doubled.
std::string CsvText(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

}  // namespace

std::string FlightCsv(const FlightRecord& r) {
  std::string csv =
      "t,x,y,z,yaw,estimate_x,estimate_y,estimate_z,reference_x,reference_y,reference_z,command,state,altitude,"
      "lidar_mode\n";
  std::size_t mode = 0;
  for (const PathSample& s : r.path) {
    while (mode + 1 < r.lidar_mode.size() && r.lidar_mode[mode + 1].first <= s.t + 1e-9) ++mode;
    const std::string state = s.state >= 0 && s.state < static_cast<int>(r.states.size()) ? r.states[s.state] : "";
    csv += Fmt("%.2f", s.t);
    for (double v : {s.truth.x(), s.truth.y(), s.truth.z()}) csv += "," + CsvNumber(v);
    csv += "," + CsvNumber(s.yaw, "%.4f");
    for (double v : {s.estimate.x(), s.estimate.y(), s.estimate.z(), s.reference.x(), s.reference.y(), s.reference.z()})
      csv += "," + CsvNumber(v);
    csv += "," + s.command + "," + CsvText(state) + "," + CsvNumber(s.altitude) + "," +
           (r.lidar_mode.empty() ? std::string() : r.lidar_mode[mode].second) + "\n";
  }
  return csv;
}

bool WriteReport(const FlightRecord& r, const std::string& dir, std::string* error) {
  if (mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    *error = "cannot create " + dir + ": " + std::strerror(errno);
    return false;
  }
  std::vector<std::pair<std::string, std::string>> figures;  // file, caption
  std::map<std::string, std::string> titles;                // file -> the section's heading
  std::map<std::string, std::string> svg;
  svg["map.svg"] = MapSvg(r, WorldExtent(r), "Top-down map");
  figures.push_back({"map.svg", "The flight from above: walls (grey) with their openings as the truth has them, obstacles, "
                                "smoke, the LiDAR returns, the path coloured by mission state, and the final window estimates "
                                "with 3-sigma ellipses of their centres. Under them, faint, the exploration's occupancy map as "
                                "the mission logged it (free and occupied, 0.2 m squares, in the mission's own frame), when "
                                "it logged one."});
  if (!r.used.empty() && r.used[0].window >= 0 && r.used[0].window < static_cast<int>(r.windows.size())) {
    const auto& w = r.windows[r.used[0].window];
    Extent z{w.center.x() - 5, w.center.x() + 5, w.center.y() - 5, w.center.y() + 5};
    svg["window.svg"] = MapSvg(r, z, "Around the window flown through: " + w.name);
  } else {
    svg["window.svg"] = NoData("Around the window", "No window was flown through.");
  }
  figures.push_back({"window.svg", "The same, 10 x 10 m around the window the mission flew through."});
  if (r.used.empty()) {
    svg["estimates.svg"] = NoData("Window estimate", "No window was flown through: no estimate to plot.");
    figures.push_back({"estimates.svg", "No window was flown through."});
  }
  for (std::size_t u = 0; u < r.used.size() && u < 4; ++u) {
    const std::string file = u == 0 ? "estimates.svg" : "estimates_" + std::to_string(u + 1) + ".svg";
    svg[file] = EstimatesSvg(r, r.used[u]);
    figures.push_back({file, std::string(u == 0 ? "The first" : "The next") + " window flown through: its estimate (#" +
                                 std::to_string(r.used[u].estimate) + ") over time with a 2-sigma band, the truth (dashed: "
                                 "the opening's centre in the middle of the wall; an estimate lies on the face the UAV "
                                 "saw), and the detections within 1.5 m of it by source. LiDAR detections carry no centre "
                                 "height or height."});
  }
  svg["valid_edges.svg"] = ValidEdgesSvg(r);
  figures.push_back({"valid_edges.svg", "When detections came: which edges of a window each depth detection saw, and the "
                                        "LiDAR edge pairs."});
  svg["altitude.svg"] = AltitudeSvg(r);
  figures.push_back({"altitude.svg", "The altitude filter's input (lower and upper rangefinders), its output and the true "
                                     "altitude; window passages marked."});
  svg["timeline.svg"] = TimelineSvg(r);
  figures.push_back({"timeline.svg", "Mission states, the LiDAR's mode, and events: errors, refused and cut commands, "
                                     "reloads, passages, collisions."});
  titles["map.svg"] = "The flight from above";
  titles["window.svg"] = "Around the window flown through";
  titles["valid_edges.svg"] = "Detections over time";
  titles["altitude.svg"] = "Altitude";
  titles["timeline.svg"] = "Mission states, LiDAR mode and events";
  for (std::size_t u = 0; u < 4; ++u)
    titles[u == 0 ? "estimates.svg" : "estimates_" + std::to_string(u + 1) + ".svg"] =
        u < r.used.size() ? "The estimate of window " + std::to_string(u + 1) + " flown through (#" +
                                std::to_string(r.used[u].estimate) + ")"
                          : "The window estimate";
  for (const auto& [file, text] : svg)
    if (!WriteFile(dir + "/" + file, text, error)) return false;
  if (!WriteFile(dir + "/flight.csv", FlightCsv(r), error)) return false;

  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + Escape(r.title) +
      "</title>\n<style>\nbody{font-family:DejaVu Sans,Arial,sans-serif;margin:24px;color:#222;max-width:1100px}\n"
      "h1{font-size:22px}h2{font-size:17px;margin-top:28px}table{border-collapse:collapse;font-size:13px}\n"
      "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}th{background:#f2f2f2}\n"
      ".ok{color:#2ca02c;font-weight:bold}.bad{color:#d62728;font-weight:bold}figure{margin:0}figcaption{font-size:13px;"
      "color:#555;max-width:900px}svg{max-width:100%;height:auto}.file{font-size:12px;font-weight:normal;color:#777}\n</style>\n</head>\n<body>\n<h1>" +
      Escape(r.title) + "</h1>\n<table>\n";
  for (const auto& [k, v] : r.summary) {
    std::string cls;
    if (k == "success") cls = v == "true" ? " class=\"ok\"" : " class=\"bad\"";
    if (k == "collisions") cls = v == "0" ? " class=\"ok\"" : " class=\"bad\"";
    html += "<tr><th>" + Escape(k) + "</th><td" + cls + ">" + Escape(v) + "</td></tr>\n";
  }
  html += "</table>\n<p>The flight record as numbers (10 Hz), for one's own plots: flight.csv beside this page.</p>\n";
  for (const auto& [file, caption] : figures) {
    std::string body = Prefixed(svg[file], file.substr(0, file.find('.')) + "-");
    const std::string title = titles.count(file) ? titles[file] : file;
    html += "<h2 id=\"" + file.substr(0, file.find('.')) + "\">" + Escape(title) + " <small class=\"file\">(" +
            Escape(file) + ")</small></h2>\n<figure>\n" + body + "<figcaption>" + Escape(caption) +
            "</figcaption>\n</figure>\n";
  }
  html += "<h2 id=\"events\">Events</h2>\n<table>\n<tr><th>t [s]</th><th>kind</th><th>what</th></tr>\n";
  std::size_t shown = 0;
  std::string last_time;
  for (const Event& e : r.events) {
    if (++shown > 500) break;
    // Events at the same time (a passage, its log line, the finish) share one time cell.
    const std::string time = Fmt("%.2f", e.t);
    html += "<tr><td>" + (time == last_time ? std::string() : time) + "</td><td>" + Escape(e.kind) + "</td><td>" +
            Escape(e.text) + "</td></tr>\n";
    last_time = time;
  }
  if (shown > 500) html += "<tr><td colspan=\"3\">… more events in mission.log</td></tr>\n";
  html += "</table>\n</body>\n</html>\n";
  return WriteFile(dir + "/report.html", html, error);
}

}  // namespace uavm::report
