// svg.h — A small SVG plotting kit for mission reports: a canvas, plot areas with axes,
// nice ticks, grid, legends, series (decimated) and markers.
//
// Everything is written as text into one <svg> element with its own xmlns, so that each
// plot is a file of its own and can also be inlined in the HTML report as it is.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace uavm::report {

// XML-escapes text for element content and attribute values.
std::string Escape(const std::string& text);
// Round numbers for axis ticks covering [lo, hi] (about `target` of them).
std::vector<double> NiceTicks(double lo, double hi, int target = 6);
// A number as a tick label: no trailing zeros, at most 4 significant digits.
std::string TickLabel(double v, double step);

class SvgCanvas {
 public:
  SvgCanvas(double width, double height) : width_(width), height_(height) {}
  void Raw(const std::string& element) { body_ += element + "\n"; }
  void Line(double x1, double y1, double x2, double y2, const std::string& style);
  void Rect(double x, double y, double w, double h, const std::string& style);
  void Circle(double x, double y, double r, const std::string& style);
  void Text(double x, double y, const std::string& text, const std::string& style = "");
  // Points "x,y x,y ..." already in pixels.
  void Polyline(const std::string& points, const std::string& style);
  void Polygon(const std::string& points, const std::string& style);
  std::string str() const;  // the whole document, <svg ...>...</svg>
  double width() const { return width_; }
  double height() const { return height_; }
  void GrowTo(double height) { height_ = std::max(height_, height); }

 private:
  double width_, height_;
  std::string body_;
};

struct AxisSpec {
  double lo = 0.0, hi = 1.0;
  std::string label;  // with its unit, e.g. "x [m]"
  bool ticks = true;  // false for rows of categories (timelines)
};

// A rectangular plot area in the canvas mapping data to pixels.
class Plot {
 public:
  // `box` in pixels: left, top, width, height of the data area (axes outside it).
  // With equal_aspect the data ranges are widened so one metre is as long either way.
  Plot(SvgCanvas* canvas, double left, double top, double width, double height, AxisSpec x, AxisSpec y,
       bool equal_aspect = false);
  double X(double v) const;
  double Y(double v) const;
  double scale_x() const { return width_ / (x_.hi - x_.lo); }
  // Axes, ticks, grid and labels; title above the area.
  void Axes(const std::string& title = "");
  // A polyline through (xs, ys) — NaN breaks it — decimated to at most `max_points`
  // (per bucket of x its first, minimum, maximum and last points, so peaks survive).
  void Series(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& color,
              const std::string& label, double stroke = 1.5, const std::string& dash = "", int max_points = 3000);
  void Points(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& color,
              const std::string& label, double radius = 2.0, int max_points = 4000);
  // A filled band between lo and hi (NaN breaks it).
  void Band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi,
            const std::string& color, const std::string& label, int max_points = 1500);
  void VerticalLine(double x, const std::string& color, const std::string& label = "", const std::string& dash = "4,3");
  // The labelled items so far: top right inside the area, or below it in columns (the
  // canvas grows to hold them).
  void Legend(bool below = false);
  SvgCanvas* canvas() const { return canvas_; }
  void AddLegend(const std::string& label, const std::string& color, const std::string& kind);
  const AxisSpec& x_axis() const { return x_; }
  const AxisSpec& y_axis() const { return y_; }

 private:
  SvgCanvas* canvas_;
  double left_, top_, width_, height_;
  AxisSpec x_, y_;
  struct LegendItem {
    std::string label, color, kind;  // kind: line, dashed, dot, band (translucent), block (opaque),
                                     // circle, square (markers)
  };
  std::vector<LegendItem> legend_;
};

}  // namespace uavm::report
