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
  int beams = 0, short_of = 0;
  bool grille = false;
  for (int k = scan.Next(from); k >= 0 && k != to; k = scan.Next(k)) {
    ++beams;
    if (!scan.HasReturn(k)) continue;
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
  if (grille) {
    ++stats->refused_blocked;
    return 0;
  }
  cuts[n_cuts++] = width;
  std::sort(cuts.begin(), cuts.begin() + n_cuts);
  // What each free part was seen to be: of the beams crossing the window line in it, how
  // many showed it open — a return from well behind the line (the room), or no return
  // where the scan would have seen a black cover (black_reach, less the margin: the cover
  // is behind the line). A part whose beams all return nothing beyond that reach is not
  // seen at all: seen obliquely from ~10 m in the sensitivity mode, a cover's far half
  // returned nothing and was reported as a 1.2 m window beside its near half's returns.
  std::array<int, kMaxCuts + 1> part_beams{}, part_seen{};
  for (int k = scan.Next(from); k >= 0 && k != to; k = scan.Next(k)) {
    const double bearing = scan.Bearing(k);
    const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
    const double along = normal.dot(dir);
    if (!(along > 1e-9)) continue;
    const double crossing = normal.dot(a) / along;  // range at which the beam meets the line
    const double u = t.dot(crossing * dir - a);
    const int part = static_cast<int>(std::upper_bound(cuts.begin(), cuts.begin() + n_cuts, u) - cuts.begin()) - 1;
    if (part < 0 || part >= n_cuts - 1) continue;
    ++part_beams[part];
    const bool seen = scan.HasReturn(k) ? normal.dot(scan.points[k] - a) > params.depth_behind
                                        : crossing + params.black_margin <= space.black_reach;
    if (seen) ++part_seen[part];
  }
  int parts = 0, unseen = 0;
  for (int i = 0; i + 1 < n_cuts; ++i) {
    const double u0 = cuts[i], u1 = cuts[i + 1];
    if (u1 - u0 < params.min_width) continue;
    if (part_beams[i] == 0 || double(part_seen[i]) / part_beams[i] < space.f_min_finite) {
      ++unseen;
      continue;
    }
    if (n_cuts == 2) {  // nothing inside the opening: the detection as it is
      out->push_back(det);
      return 1;
    }
    LidarWindowDetection part = det;
    part.e1 = BodyToWorld2D(pose, a + u0 * t);
    part.e2 = BodyToWorld2D(pose, a + u1 * t);
    part.part = true;
    out->push_back(part);
    ++parts;
  }
  if (parts == 0) {
    if (unseen > 0) ++stats->refused_unseen;
    else ++stats->refused_blocked;
  } else {
    ++stats->divided;
  }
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

bool WithinThreshold(const LidarWindowDetection& window, const Pose& pose, double zone) {
  const Eigen::Vector2d along = window.e2 - window.e1;
  const double w = along.norm();
  if (!(w > 1e-6)) return false;
  const Eigen::Vector2d u = along / w, n(-u.y(), u.x());
  const Eigen::Vector2d o = pose.position.head<2>() - window.e1;
  const double t = o.dot(u);
  return std::abs(o.dot(n)) < zone && t > -zone && t < w + zone;
}

bool SeenFromThreshold(const LidarWindowDetection& far, const LidarWindowDetection& near, const Pose& pose,
                       double zone, double min_depth) {
  if (!WithinThreshold(near, pose, zone)) return false;
  const Eigen::Vector2d u = (near.e2 - near.e1).normalized(), n(-u.y(), u.x());
  return std::abs((0.5 * (far.e1 + far.e2) - near.e1).dot(n)) > min_depth;
}

}  // namespace uavm
