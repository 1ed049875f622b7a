// facade_lines.cc — Wall lines of the outdoor mode's scans, merged per wall.
#include "engine/perception/facade_lines.h"

#include <algorithm>
#include <cmath>

namespace uavm {

void FacadeLine::AddOpenSpan(double a, double b) {
  for (int k = 0; k < open_span_count; ++k) {
    Eigen::Vector2d& o = open_spans[k];
    if (b >= o.x() && a <= o.y()) {  // overlapping: one stretch
      o = {std::min(o.x(), a), std::max(o.y(), b)};
      return;
    }
  }
  if (open_span_count < kMaxOpenSpans) {
    open_spans[open_span_count++] = {a, b};
    return;
  }
  int narrowest = 0;  // full: the widest stretches stay
  for (int k = 1; k < open_span_count; ++k)
    if (open_spans[k].y() - open_spans[k].x() < open_spans[narrowest].y() - open_spans[narrowest].x()) narrowest = k;
  if (b - a > open_spans[narrowest].y() - open_spans[narrowest].x()) open_spans[narrowest] = {a, b};
}

FacadeLines::FacadeLines(const FacadeLinesSettings& params) : params_(params) {
  lines_.reserve(static_cast<std::size_t>(std::max(1, params_.max_lines)));
}

void FacadeLines::NextScan() {
  for (FacadeLine& l : lines_) ++l.age;
  lines_.erase(std::remove_if(lines_.begin(), lines_.end(),
                              [&](const FacadeLine& l) { return l.age > params_.memory_scans; }),
               lines_.end());
}

void FacadeLines::AddScan(const PreparedScan& scan, const std::vector<ScanSegment>& leaves, const Pose& pose) {
  const int n = scan.size();
  if (n == 0 || !pose.IsFinite()) return;
  // Where the scan plane, tilted by roll and pitch, meets the ground: along body bearing
  // b a beam falls by sin(p) cos(b) - cos(p) sin(r) sin(b) per metre.
  const double h = pose.position.z();
  const double sp = std::sin(pose.pitch), cp = std::cos(pose.pitch), sr = std::sin(pose.roll);
  auto maybe_ground = [&](int b) {
    const double bearing = scan.Bearing(b);
    const double fall = sp * std::cos(bearing) - cp * sr * std::sin(bearing);
    if (!(fall > 1e-6) || !(h > 0.0)) return false;
    const double r_ground = h / fall, r = scan.ranges[static_cast<std::size_t>(b)];
    return std::abs(r - r_ground) < params_.ground_margin * r_ground;
  };
  for (const ScanSegment& s : leaves) {
    if (s.count < params_.min_beams) continue;
    // Contiguous pieces of the segment's returns that are not the ground.
    piece_.clear();
    for (int k = 0; k < s.count; ++k) {
      const int b = (s.first + k) % n;
      if (!scan.HasReturn(b) || maybe_ground(b)) continue;
      if (!piece_.empty() && (scan.points[b] - scan.points[piece_.back()]).norm() > params_.max_gap) {
        AddPiece(scan, piece_, pose);
        piece_.clear();
      }
      piece_.push_back(b);
    }
    AddPiece(scan, piece_, pose);
  }
  SeeThrough(scan, pose);
}

void FacadeLines::SeeThrough(const PreparedScan& scan, const Pose& pose) {
  const Eigen::Vector2d o = pose.position.head<2>();
  const int n = scan.size();
  const int k = std::max(1, params_.through_beams);
  for (FacadeLine& l : lines_) {
    if (std::abs(l.z - pose.position.z()) > params_.merge_dz) continue;
    const Eigen::Vector2d inward = -l.outward;
    const double d0 = inward.dot(l.point - o);
    if (!(d0 > 0.0)) continue;  // seen from behind: not the side the line was seen from
    // Within the seen extent: runs of consecutive beams all returning from well behind the
    // line, wider than a window (open_width).
    bool in_run = false;
    double run_lo = 0.0, run_hi = 0.0;
    auto close_run = [&] {
      if (in_run && run_hi - run_lo >= params_.open_width) l.AddOpenSpan(run_lo, run_hi);
      in_run = false;
    };
    for (int i = 0; i < n; ++i) {
      const double b = pose.yaw + scan.Bearing(i);
      const Eigen::Vector2d u(std::cos(b), std::sin(b));
      const double c = u.dot(inward);
      const double s = c > 0.1 ? l.direction.dot(o + (d0 / c) * u - l.point) : -1.0;
      if (!(s >= 0.0 && s <= l.length)) {
        close_run();
        continue;
      }
      const bool through = scan.HasReturn(i) && scan.ranges[static_cast<std::size_t>(i)] * c - d0 >= params_.through_depth;
      if (!through) {
        close_run();
        continue;
      }
      if (!in_run) run_lo = run_hi = s;
      in_run = true;
      run_lo = std::min(run_lo, s);
      run_hi = std::max(run_hi, s);
    }
    close_run();
    for (const bool after : {true, false}) {
      past_.clear();
      for (int i = 0; i < n; ++i) {
        if (!scan.HasReturn(i)) continue;
        const double b = pose.yaw + scan.Bearing(i);
        const Eigen::Vector2d u(std::cos(b), std::sin(b));
        const double c = u.dot(inward);
        if (!(c > 0.1)) continue;
        const double s = l.direction.dot(o + (d0 / c) * u - l.point);
        const double beyond = after ? s - l.length : -s;  // past the end, along the line
        if (beyond <= 0.0 || beyond > params_.reach) continue;
        if (scan.ranges[static_cast<std::size_t>(i)] * c - d0 >= params_.through_depth) past_.push_back(beyond);
      }
      if (static_cast<int>(past_.size()) < k) continue;
      std::nth_element(past_.begin(), past_.begin() + (k - 1), past_.end());
      const double at = past_[static_cast<std::size_t>(k - 1)];
      if (after) l.open_after = std::min(l.open_after, l.length + at);
      else l.open_before = std::max(l.open_before, -at);
    }
  }
}

void FacadeLines::AddPiece(const PreparedScan& scan, const std::vector<int>& beams, const Pose& pose) {
  const int returns = static_cast<int>(beams.size());
  if (returns < params_.min_beams) return;
  // A line fitted to the returns (principal axis): its ends alone turn a 1 m wall by the
  // range noise of two beams, and the line is extended metres beyond them.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const int b : beams) mean += scan.points[b];
  mean /= returns;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const int b : beams) {
    const Eigen::Vector2d d = scan.points[b] - mean;
    cov += d * d.transpose();
  }
  // Principal direction of the 2x2 covariance, in closed form.
  const double angle = 0.5 * std::atan2(2.0 * cov(0, 1), cov(0, 0) - cov(1, 1));
  Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d p_first = scan.points[beams.front()], p_last = scan.points[beams.back()];
  if (dir.dot(p_last - p_first) < 0.0) dir = -dir;
  const double t0 = dir.dot(p_first - mean), t1 = dir.dot(p_last - mean);
  if (t1 - t0 < params_.min_length) return;
  // The wall seen from the UAV (the scan's origin): the outward normal points at it.
  Eigen::Vector2d normal(-dir.y(), dir.x());
  if (normal.dot(-mean) < 0.0) normal = -normal;
  double sum_sq = 0.0;
  for (const int b : beams) sum_sq += std::pow(normal.dot(scan.points[b] - mean), 2);
  if (std::sqrt(sum_sq / returns) > params_.max_rms) return;
  const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
  auto rotate = [&](const Eigen::Vector2d& v) { return Eigen::Vector2d(c * v.x() - sn * v.y(), sn * v.x() + c * v.y()); };
  const BodyToWorld2DTransform to_world(pose);
  FacadeLine seen;
  seen.point = to_world(mean + t0 * dir);
  seen.direction = rotate(dir);
  seen.length = t1 - t0;
  seen.outward = rotate(normal);
  seen.z = pose.position.z();
  seen.fit_length = seen.length;
  const Eigen::Vector2d uav = pose.position.head<2>();
  seen.seen_from_min = seen.seen_from_max = seen.direction.dot(uav - seen.point);
  seen.distance_min = seen.distance_max = seen.outward.dot(uav - seen.point);
  Add(seen, uav);
}

void FacadeLines::Add(const FacadeLine& seen, const Eigen::Vector2d& uav) {
  for (FacadeLine& l : lines_) {
    if (std::abs(l.z - seen.z) > params_.merge_dz) continue;
    if (l.outward.dot(seen.outward) < std::cos(params_.merge_angle)) continue;  // another wall, or its back
    const Eigen::Vector2d seen_end = seen.point + seen.length * seen.direction;
    if (std::abs(l.outward.dot(seen.point - l.point)) > params_.merge_offset ||
        std::abs(l.outward.dot(seen_end - l.point)) > params_.merge_offset)
      continue;
    // The same wall: the extent is the union along the line; the line itself is the one
    // fitted to the longest segment (the best placed), whose extent is carried over.
    const Eigen::Vector2d l_end = l.point + l.length * l.direction;
    const FacadeLine& base = seen.fit_length > l.fit_length ? seen : l;
    const Eigen::Vector2d dir = base.direction;
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (const Eigen::Vector2d& p : {l.point, l_end, seen.point, seen_end}) {
      const double t = dir.dot(p - base.point);
      lo = first ? t : std::min(lo, t);
      hi = first ? t : std::max(hi, t);
      first = false;
    }
    FacadeLine merged = base;
    merged.point = base.point + lo * dir;
    merged.length = hi - lo;
    merged.age = 0;
    // Where it was seen from, in the merged line's terms (the lines differ by less than
    // merge_angle, merge_offset: the old extremes carry over along them).
    const double shift = (l.point - merged.point).dot(dir), off = (l.point - merged.point).dot(merged.outward);
    const double s_now = dir.dot(uav - merged.point), d_now = merged.outward.dot(uav - merged.point);
    merged.seen_from_min = std::min(l.seen_from_min + shift, s_now);
    merged.seen_from_max = std::max(l.seen_from_max + shift, s_now);
    merged.distance_min = std::min(l.distance_min + off, d_now);
    merged.distance_max = std::max(l.distance_max + off, d_now);
    // The places seen through, on the merged line (and never inside its seen extent).
    merged.open_before = std::min(0.0, std::max(l.open_before + shift, seen.open_before + (seen.point - merged.point).dot(dir)));
    merged.open_after = std::max(merged.length, std::min(l.open_after + shift, seen.open_after + (seen.point - merged.point).dot(dir)));
    // The stretches seen through, on the merged line.
    merged.open_span_count = 0;
    for (const FacadeLine* src : {static_cast<const FacadeLine*>(&l), &seen}) {
      const double d = (src->point - merged.point).dot(dir);
      for (int k = 0; k < src->open_span_count; ++k)
        merged.AddOpenSpan(src->open_spans[k].x() + d, src->open_spans[k].y() + d);
    }
    merged.confirmed = l.confirmed || merged.seen_from_max - merged.seen_from_min >= params_.confirm_travel ||
                       merged.distance_max - merged.distance_min >= params_.confirm_travel;
    l = merged;
    return;
  }
  if (static_cast<int>(lines_.size()) >= params_.max_lines) {
    // Fixed storage: the oldest line makes room.
    auto oldest = std::max_element(lines_.begin(), lines_.end(),
                                   [](const FacadeLine& a, const FacadeLine& b) { return a.age < b.age; });
    *oldest = seen;
    return;
  }
  lines_.push_back(seen);
}

}  // namespace uavm
