// svg.cc — The plotting kit (see svg.h).
#include "drivers/report/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace uavm::report {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

const char* kFont = "font-family:DejaVu Sans,Arial,sans-serif";

}  // namespace

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  // Steps 1, 2, 2.5, 5 times a power of ten: the smallest not under the raw step, or a
  // smaller one while fewer than two ticks would fall in the range.
  const double raw = (hi - lo) / std::max(1, target);
  const double mags[] = {1.0, 2.0, 2.5, 5.0};
  int e = static_cast<int>(std::floor(std::log10(raw))), m = 0;
  auto step_of = [&](int ee, int mm) { return mags[mm] * std::pow(10.0, ee); };
  while (step_of(e, m) < raw * (1 - 1e-9)) {
    if (++m == 4) m = 0, ++e;
  }
  for (int attempt = 0; attempt < 8; ++attempt) {
    const double step = step_of(e, m);
    ticks.clear();
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
      ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    if (ticks.size() >= 2) break;
    if (--m < 0) m = 3, --e;
  }
  return ticks;
}

std::string TickLabel(double v, double step) {
  // As many decimals as the step has (0.25 -> 2, 0.1 -> 1, 5 -> 0).
  int decimals = 0;
  for (double scaled = step; decimals < 6 && std::abs(scaled - std::round(scaled)) > 1e-6 * std::max(1.0, scaled);
       scaled *= 10.0)
    ++decimals;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void SvgCanvas::Line(double x1, double y1, double x2, double y2, const std::string& style) {
  body_ += "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" + Num(y2) + "\" " + style + "/>\n";
}

void SvgCanvas::Rect(double x, double y, double w, double h, const std::string& style) {
  body_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(std::max(w, 0.0)) + "\" height=\"" +
           Num(std::max(h, 0.0)) + "\" " + style + "/>\n";
}

void SvgCanvas::Circle(double x, double y, double r, const std::string& style) {
  body_ += "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(y) + "\" r=\"" + Num(r) + "\" " + style + "/>\n";
}

void SvgCanvas::Text(double x, double y, const std::string& text, const std::string& style) {
  body_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" style=\"" + kFont + ";" + style + "\">" + Escape(text) + "</text>\n";
}

void SvgCanvas::Polyline(const std::string& points, const std::string& style) {
  if (!points.empty()) body_ += "<polyline fill=\"none\" points=\"" + points + "\" " + style + "/>\n";
}

void SvgCanvas::Polygon(const std::string& points, const std::string& style) {
  if (!points.empty()) body_ += "<polygon points=\"" + points + "\" " + style + "/>\n";
}

std::string SvgCanvas::str() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(width_) + "\" height=\"" + Num(height_) +
         "\" viewBox=\"0 0 " + Num(width_) + " " + Num(height_) + "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
         body_ + "</svg>\n";
}

Plot::Plot(SvgCanvas* canvas, double left, double top, double width, double height, AxisSpec x, AxisSpec y,
           bool equal_aspect)
    : canvas_(canvas), left_(left), top_(top), width_(width), height_(height), x_(std::move(x)), y_(std::move(y)) {
  for (AxisSpec* a : {&x_, &y_}) {
    if (!std::isfinite(a->lo) || !std::isfinite(a->hi)) a->lo = 0, a->hi = 1;
    if (a->hi - a->lo < 1e-9) {
      const double mid = 0.5 * (a->lo + a->hi), half = std::max(1e-3, std::abs(mid) * 0.05);
      a->lo = mid - half;
      a->hi = mid + half;
    }
  }
  if (equal_aspect) {
    const double sx = width_ / (x_.hi - x_.lo), sy = height_ / (y_.hi - y_.lo);
    const double s = std::min(sx, sy);
    const double cx = 0.5 * (x_.lo + x_.hi), cy = 0.5 * (y_.lo + y_.hi);
    x_.lo = cx - 0.5 * width_ / s;
    x_.hi = cx + 0.5 * width_ / s;
    y_.lo = cy - 0.5 * height_ / s;
    y_.hi = cy + 0.5 * height_ / s;
  }
}

double Plot::X(double v) const { return left_ + (v - x_.lo) / (x_.hi - x_.lo) * width_; }
double Plot::Y(double v) const { return top_ + height_ - (v - y_.lo) / (y_.hi - y_.lo) * height_; }

void Plot::Axes(const std::string& title) {
  SvgCanvas& c = *canvas_;
  c.Rect(left_, top_, width_, height_, "fill=\"none\" stroke=\"#444\" stroke-width=\"1\"");
  const std::vector<double> xt = NiceTicks(x_.lo, x_.hi, std::max(3, static_cast<int>(width_ / 90)));
  const std::vector<double> yt = NiceTicks(y_.lo, y_.hi, std::max(3, static_cast<int>(height_ / 50)));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double v : xt) {
    const double px = X(v);
    c.Line(px, top_, px, top_ + height_, "stroke=\"#e4e4e4\" stroke-width=\"1\"");
    c.Line(px, top_ + height_, px, top_ + height_ + 5, "stroke=\"#444\" stroke-width=\"1\"");
    c.Text(px, top_ + height_ + 18, TickLabel(v, xstep), "font-size:12px;text-anchor:middle;fill:#333");
  }
  for (double v : yt) {
    if (!y_.ticks) break;
    const double py = Y(v);
    c.Line(left_, py, left_ + width_, py, "stroke=\"#e4e4e4\" stroke-width=\"1\"");
    c.Line(left_ - 5, py, left_, py, "stroke=\"#444\" stroke-width=\"1\"");
    c.Text(left_ - 8, py + 4, TickLabel(v, ystep), "font-size:12px;text-anchor:end;fill:#333");
  }
  c.Text(left_ + width_ / 2, top_ + height_ + 36, x_.label, "font-size:13px;text-anchor:middle;fill:#222");
  const double ly = top_ + height_ / 2;
  c.Raw("<text transform=\"translate(" + Num(left_ - 48) + "," + Num(ly) +
        ") rotate(-90)\" style=\"font-family:DejaVu Sans,Arial,sans-serif;font-size:13px;text-anchor:middle;fill:#222\">" +
        Escape(y_.label) + "</text>");
  if (!title.empty()) c.Text(left_, top_ - 8, title, "font-size:14px;font-weight:bold;fill:#111");
}

void Plot::AddLegend(const std::string& label, const std::string& color, const std::string& kind) {
  if (label.empty()) return;
  for (const auto& l : legend_)
    if (l.label == label) return;
  legend_.push_back({label, color, kind});
}

namespace {

// Indices to keep of a series of n points: all when few, else per bucket the first,
// the extremes in y and the last.
std::vector<std::size_t> Decimate(const std::vector<double>& ys, int max_points) {
  const std::size_t n = ys.size();
  std::vector<std::size_t> keep;
  if (static_cast<int>(n) <= max_points) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  const std::size_t buckets = static_cast<std::size_t>(std::max(1, max_points / 4));
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t i0 = b * n / buckets, i1 = std::max(i0 + 1, (b + 1) * n / buckets);
    std::size_t lo = i0, hi = i0;
    for (std::size_t i = i0; i < i1; ++i) {
      if (!std::isfinite(ys[i])) {  // breaks survive decimation
        keep.push_back(i);
        continue;
      }
      if (!std::isfinite(ys[lo]) || ys[i] < ys[lo]) lo = i;
      if (!std::isfinite(ys[hi]) || ys[i] > ys[hi]) hi = i;
    }
    for (std::size_t i : {i0, std::min(lo, hi), std::max(lo, hi), i1 - 1}) keep.push_back(i);
  }
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  return keep;
}

}  // namespace

void Plot::Series(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& color,
                  const std::string& label, double stroke, const std::string& dash, int max_points) {
  const std::string style = "stroke=\"" + color + "\" stroke-width=\"" + Num(stroke) + "\" stroke-linejoin=\"round\"" +
                            (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"");
  std::string pts;
  int count = 0;
  for (std::size_t i : Decimate(ys, max_points)) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      if (count > 1) canvas_->Polyline(pts, style);
      pts.clear();
      count = 0;
      continue;
    }
    pts += Num(X(xs[i])) + "," + Num(Y(ys[i])) + " ";
    ++count;
  }
  if (count > 1) canvas_->Polyline(pts, style);
  if (count == 1) canvas_->Circle(X(xs.back()), Y(ys.back()), stroke, "fill=\"" + color + "\"");
  AddLegend(label, color, dash.empty() ? "line" : "dashed");
}

void Plot::Points(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& color,
                  const std::string& label, double radius, int max_points) {
  const std::size_t n = xs.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / std::max(1, max_points));
  std::string path;  // one path of tiny squares: far lighter for a browser than circles
  for (std::size_t i = 0; i < n; i += stride) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    const double px = X(xs[i]), py = Y(ys[i]);
    path += "M" + Num(px - radius) + " " + Num(py - radius) + "h" + Num(2 * radius) + "v" + Num(2 * radius) + "h" +
            Num(-2 * radius) + "z";
  }
  if (!path.empty()) canvas_->Raw("<path d=\"" + path + "\" fill=\"" + color + "\"/>");
  AddLegend(label, color, "dot");
}

void Plot::Band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi,
                const std::string& color, const std::string& label, int max_points) {
  const std::size_t n = xs.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / std::max(1, max_points));
  std::vector<std::size_t> run;
  auto flush = [&]() {
    if (run.size() > 1) {
      std::string pts;
      for (std::size_t i : run) pts += Num(X(xs[i])) + "," + Num(Y(hi[i])) + " ";
      for (auto it = run.rbegin(); it != run.rend(); ++it) pts += Num(X(xs[*it])) + "," + Num(Y(lo[*it])) + " ";
      canvas_->Polygon(pts, "fill=\"" + color + "\" fill-opacity=\"0.25\" stroke=\"none\"");
    }
    run.clear();
  };
  for (std::size_t i = 0; i < n; i += stride) {
    if (!std::isfinite(xs[i]) || !std::isfinite(lo[i]) || !std::isfinite(hi[i])) {
      flush();
      continue;
    }
    run.push_back(i);
  }
  flush();
  AddLegend(label, color, "band");
}

void Plot::VerticalLine(double x, const std::string& color, const std::string& label, const std::string& dash) {
  if (x < x_.lo || x > x_.hi) return;
  canvas_->Line(X(x), top_, X(x), top_ + height_,
                "stroke=\"" + color + "\" stroke-width=\"1.2\"" + (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\""));
  AddLegend(label, color, "dashed");
}

void Plot::Legend(bool below) {
  if (legend_.empty()) return;
  SvgCanvas& c = *canvas_;
  double item_w = 0;
  for (const auto& l : legend_) item_w = std::max(item_w, 6.8 * l.label.size() + 40);
  const int columns = below ? std::max(1, static_cast<int>((width_ + 60) / item_w)) : 1;
  const int rows = static_cast<int>((legend_.size() + columns - 1) / columns);
  const double row = 17, w = item_w * columns, h = row * rows + 8;
  double x0 = left_ + width_ - w - 6, y0 = top_ + 6;
  if (below) {
    x0 = left_;
    y0 = top_ + height_ + 46;
    c.GrowTo(y0 + h + 10);
  }
  c.Rect(x0, y0, w, h, "fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\" stroke-width=\"0.8\"");
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const LegendItem& l = legend_[i];
    const double x = x0 + item_w * (static_cast<int>(i) / rows);
    const double y = y0 + 4 + row * (static_cast<int>(i) % rows) + row / 2;
    if (l.kind == "dot") {
      c.Rect(x + 14, y - 3, 6, 6, "fill=\"" + l.color + "\"");
    } else if (l.kind == "circle") {  // a marker: the start of a path
      c.Circle(x + 17, y, 5, "fill=\"" + l.color + "\" stroke=\"black\"");
    } else if (l.kind == "square") {  // a marker: the end of a path
      c.Rect(x + 12, y - 5, 10, 10, "fill=\"" + l.color + "\" stroke=\"black\"");
    } else if (l.kind == "band" || l.kind == "block") {
      c.Rect(x + 6, y - 5, 22, 10, "fill=\"" + l.color + "\" fill-opacity=\"" + (l.kind == "band" ? "0.35" : "1") + "\"");
    } else {
      c.Line(x + 6, y, x + 28, y,
             "stroke=\"" + l.color + "\" stroke-width=\"2\"" + (l.kind == "dashed" ? " stroke-dasharray=\"4,3\"" : ""));
    }
    c.Text(x + 34, y + 4, l.label, "font-size:12px;fill:#222");
  }
}

}  // namespace uavm::report
