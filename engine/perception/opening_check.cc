// opening_check.cc — Perpendicular SPACE_IS_EMPTY and the free parts of an opening.
#include "engine/perception/opening_check.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace uavm {

namespace {

// At most this many returns inside one opening are kept as cuts; more than that is no
// opening a UAV flies through (a grille), and the array stays on the stack.
constexpr int kMaxCuts = 64;

}  // namespace

int CheckOpening(const PreparedScan& scan, const Pose& pose, bool inside, const LidarWindowDetection& det,
                 const OpeningCheckParams& params, const SpaceIsEmptyThresholds& space,
                 std::vector<LidarWindowDetection>* out,
                 OpeningCheckStats* stats) {
  ++stats->checked;
  const int n = scan.size();
  if (n == 0 || det.beam1 < 0 || det.beam2 < 0 || det.beam1 >= n || det.beam2 >= n) {
    out->push_back(det);  // nothing to check against: the detector's verdict stands
    return 1;
  }
  // The window line in the scan (body) frame: u along it from e1, depth along the normal
  // away from the sensor.
  const Eigen::Vector2d a = WorldToBody2D(pose, det.e1), b = WorldToBody2D(pose, det.e2);
  const double width = (b - a).norm();
  if (!(width > 1e-6)) return 0;
  const Eigen::Vector2d t = (b - a) / width;
  Eigen::Vector2d normal(-t.y(), t.x());
  if (normal.dot(a) < 0.0) normal = -normal;
  const double beyond = inside ? space.d_empty : space.d_beyond_outside;
  // The beams strictly between the edges, the shorter way round.
  int from = det.beam1, to = det.beam2;
  if (scan.circular) {
    int forward = to - from;
    if (forward < 0) forward += n;
    if (forward > n / 2) std::swap(from, to);
  } else if (from > to) {
    std::swap(from, to);
  }
  std::array<double, kMaxCuts + 2> cuts;
  int n_cuts = 0;
  cuts[n_cuts++] = 0.0;
  int beams = 0, short_of = 0, finite = 0;
  bool grille = false;
  for (int k = scan.Next(from); k >= 0 && k != to; k = scan.Next(k)) {
    ++beams;
    if (!scan.HasReturn(k)) continue;
    ++finite;
    const Eigen::Vector2d rel = scan.points[k] - a;
    const double depth = normal.dot(rel);  // perpendicular to the window, not along the beam
    if (depth <= beyond) ++short_of;
    const double u = t.dot(rel);
    if (depth >= -params.depth_front && depth <= params.depth_behind && u > 0.0 && u < width) {
      if (n_cuts < kMaxCuts + 1) cuts[n_cuts++] = u;
      else grille = true;
    }
  }
  if (beams == 0 || double(short_of) / beams >= space.f_max) {
    ++stats->refused_recess;
    return 0;
  }
  // Nothing came back from between the edges: open sky, or a black cover beyond what
  // the scan sees black to. The cover is behind the line, so the margin.
  const double far_edge = std::max(a.norm(), b.norm());
  if (double(finite) / beams < space.f_min_finite && far_edge + params.black_margin > space.black_reach) {
    ++stats->refused_unseen;
    return 0;
  }
  if (grille) {
    ++stats->refused_blocked;
    return 0;
  }
  cuts[n_cuts++] = width;
  std::sort(cuts.begin(), cuts.begin() + n_cuts);
  if (n_cuts == 2) {  // nothing inside the opening
    out->push_back(det);
    return 1;
  }
  int parts = 0;
  for (int i = 0; i + 1 < n_cuts; ++i) {
    const double u0 = cuts[i], u1 = cuts[i + 1];
    if (u1 - u0 < params.min_width) continue;
    LidarWindowDetection part = det;
    part.e1 = BodyToWorld2D(pose, a + u0 * t);
    part.e2 = BodyToWorld2D(pose, a + u1 * t);
    out->push_back(part);
    ++parts;
  }
  if (parts == 0) ++stats->refused_blocked;
  else ++stats->divided;
  return parts;
}

bool SeenThrough(const LidarWindowDetection& far, const LidarWindowDetection& near, const Pose& pose,
                 double min_depth) {
  const Eigen::Vector2d o = pose.position.head<2>();
  const Eigen::Vector2d c = 0.5 * (far.e1 + far.e2) - o;  // ray o + s c, s in (0, 1)
  const Eigen::Vector2d p = near.e1 - o, q = near.e2 - near.e1;
  const double den = c.x() * q.y() - c.y() * q.x();
  if (std::abs(den) < 1e-12) return false;
  const double s = (p.x() * q.y() - p.y() * q.x()) / den;
  const double u = (p.x() * c.y() - p.y() * c.x()) / den;
  if (u < 0.0 || u > 1.0 || s <= 0.0) return false;
  return (1.0 - s) * c.norm() > min_depth;  // near's line crossed well before far's centre
}

}  // namespace uavm
