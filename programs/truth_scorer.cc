// truth_scorer.cc — Scoring a flight against the simulator's truth (see truth_scorer.h).
#include "programs/truth_scorer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/angles.h"

namespace uavm::programs {

void TruthScorer::OnTick(const sim::Simulator& s, const std::vector<WindowEstimate>& estimates, int used_window,
                         bool hover, int mission_errors) {
  // Estimates live in the frame of the UAV's localisation; scored in the true frame they
  // would carry the localisation error (GPS-like outside) as well.
  const Eigen::Vector3d shift = s.EstimatedPose().position - s.truth().position;
  for (const WindowEstimate& e : estimates) {
    const Eigen::Vector3d frame = FrameError(e, shift);
    if (e.id == used_window) {
      Used u{e.id, e};
      u.estimate.x.head<3>() -= frame;
      used_.push_back(u);
    }
    if (!e.safe) continue;
    const Eigen::Vector3d c = e.x.head<3>() - frame;
    double nearest = std::numeric_limits<double>::infinity(), open = nearest;
    const sim::WorldWindow* at = nullptr;
    bool part = false;
    for (const sim::WorldWindow& w : s.windows()) {
      const double d = sim::ApertureDistance(w, c);
      if (d < nearest) nearest = d, at = &w;
      if (w.state != sim::OpeningState::kOpen) continue;
      open = std::min(open, std::min(d, BandDistance(w, c, e.x[kHeight])));
      part = part || PassablePartOf(w, c, e.x[kWidth]);
    }
    if (part) open = 0.0;
    auto [it, first] = safe_.try_emplace(e.id);
    SafeEstimateScore& k = it->second;
    if (first) {
      k.id = e.id;
      k.t_first_s = s.time();
    }
    // Kept at its worst: a SAFE estimate away from an open window is a false one
    // whenever it is, even if it converges later.
    if (first || open > k.open_distance_m) {
      k.x = c;
      k.nearest = at ? at->name : "";
      k.state = at ? sim::ToString(at->state) : "";
      k.distance_m = nearest;
      k.open_distance_m = open;
      k.false_safe = !(open <= kFalseSafeDistance);
      k.t_worst_s = s.time();
      k.shift = frame;
    }
  }
  if (mission_errors > 0 && !after_error_) {
    after_error_.emplace();
    after_error_->t_s = s.time();
    error_position_ = s.truth().position;
    return;  // the tick that raised it sent the failsafe hover: counted from the next on
  }
  if (after_error_) {
    AfterFirstError& a = *after_error_;
    ++a.ticks;
    if (hover) ++a.hover_ticks;
    a.drift_m = std::max(a.drift_m, (s.truth().position - error_position_).norm());
    if (s.time() >= a.t_s + 1.0) a.max_speed_after_1s_mps = std::max(a.max_speed_after_1s_mps, s.truth().velocity.norm());
  }
}

// The detector reports a window with an obstacle close behind it (a cabinet over part of
// its width) as its free part (CheckOpening), whose centre lies off the window's by up to
// half the obstacle's width: 0.57 m for a 1.45 m part of a 2.58 m window (generated
// obstacle_behind 37). Such an estimate is in the open window — flown through at its
// centre, the UAV passes the window — and it is not scored by the distance to the window's
// centre: its whole width must lie within the aperture (to kPartTolerance, the edges'
// quantisation at range), its centre in the wall (to kFalseSafeDistance beyond its faces)
// and at the window's altitude (to kFalseSafeDistance).
bool TruthScorer::PassablePartOf(const sim::WorldWindow& w, const Eigen::Vector3d& c, double width) {
  const Eigen::Vector3d d = c - w.geometry.center;
  const Eigen::Vector3d n(std::cos(w.geometry.yaw), std::sin(w.geometry.yaw), 0.0);
  const Eigen::Vector3d along(-n.y(), n.x(), 0.0);
  const double off_plane = std::max(0.0, std::abs(d.dot(n)) - 0.5 * w.thickness);
  return off_plane <= kFalseSafeDistance && std::abs(d.z()) <= kFalseSafeDistance && width > 0.0 &&
         std::abs(d.dot(along)) + 0.5 * width <= 0.5 * w.geometry.width + kPartTolerance;
}

// A LiDAR-only estimate that fits several a-priori windows is the band of their openings
// common to all (CommonAprioriOpening): of a 1.95 m high window with a 1.48 m one whose
// opening overlaps its lower half, the 0.92 m band above the sill, centred 0.52 m below
// the window's centre (generated windy 20). Flown through at its centre, the UAV passes
// the window; its altitude is not scored by the window's centre.
double TruthScorer::BandDistance(const sim::WorldWindow& w, const Eigen::Vector3d& c, double height) {
  if (!(height > 0.0) || !(std::abs(c.z() - w.geometry.center.z()) + 0.5 * height <=
                           0.5 * w.geometry.height + kPartTolerance))
    return std::numeric_limits<double>::infinity();
  Eigen::Vector3d at = c;
  at.z() = w.geometry.center.z();
  return sim::ApertureDistance(w, at);
}

Eigen::Vector3d TruthScorer::FrameError(const WindowEstimate& e, const Eigen::Vector3d& shift) {
  // An estimate is made of detections placed with the pose of their scan: it carries the
  // localisation's error of the moments it was corrected, not of now. Under a drifting
  // localisation (the windy worlds: sigma 0.36 m over ~40 s) the two differ by tens of
  // centimetres, and an estimate last seen seconds ago would be scored by a drift that
  // happened after it was made. So the error is the one at its last correction.
  auto [it, first] = frames_.try_emplace(e.id);
  Frame& f = it->second;
  if (first || e.last_correction_time != f.corrected_at) {
    f.corrected_at = e.last_correction_time;
    f.error = shift;
  }
  Eigen::Vector3d error = f.error;
  // Its altitude comes from the localisation only through depth detections (the camera's
  // pose). LiDAR detections do not measure it and an estimate started from one takes the
  // a-priori window's altitude, which is given in the true frame: an altitude estimate off
  // by a sill's height (or a storey's) says nothing about such an estimate.
  if (e.depth_detections == 0) error.z() = 0.0;
  return error;
}

std::vector<WindowScore> TruthScorer::WindowScores(const sim::Simulator& s) const {
  std::vector<WindowScore> out;
  for (const Used& u : used_) {
    const WindowEstimate& est = u.estimate;
    const sim::WorldWindow* truth = nullptr;
    double best = 1e9;
    for (const auto& w : s.windows()) {
      const double d = sim::ApertureDistance(w, est.x.head<3>());
      if (d < best) best = d, truth = &w;
    }
    if (!truth) continue;
    double yaw = std::abs(AngleDifference(est.x[kPhi], truth->geometry.yaw));
    yaw = std::min(yaw, kPi - yaw);  // a window's normal may point either way
    WindowScore w;
    w.estimate_id = u.id;
    w.window = truth->name;
    w.state = sim::ToString(truth->state);
    w.position_m = best;
    w.yaw_rad = yaw;
    w.width_m = std::abs(est.x[kWidth] - truth->geometry.width);
    w.height_m = std::abs(est.x[kHeight] - truth->geometry.height);
    out.push_back(w);
  }
  return out;
}

std::vector<SafeEstimateScore> TruthScorer::SafeEstimates() const {
  std::vector<SafeEstimateScore> out;
  for (const auto& [id, k] : safe_) out.push_back(k);
  return out;
}

int TruthScorer::FalseSafeCount() const {
  int n = 0;
  for (const auto& [id, k] : safe_) n += k.false_safe ? 1 : 0;
  return n;
}

Json ToJson(const std::vector<WindowScore>& scores) {
  Json a = Json::array();
  for (const WindowScore& w : scores)
    a.push_back({{"window", w.window}, {"state", w.state}, {"estimate_id", w.estimate_id},
                 {"position_m", Rounded(w.position_m)}, {"yaw_rad", Rounded(w.yaw_rad)},
                 {"width_m", Rounded(w.width_m)}, {"height_m", Rounded(w.height_m)}});
  return a;
}

Json ToJson(const std::vector<SafeEstimateScore>& estimates) {
  Json a = Json::array();
  for (const SafeEstimateScore& k : estimates)
    a.push_back({{"id", k.id}, {"x", Rounded(k.x.x())}, {"y", Rounded(k.x.y())}, {"z", Rounded(k.x.z())},
                 {"nearest", k.nearest.empty() ? Json(nullptr) : Json(k.nearest)},
                 {"state", k.state.empty() ? Json(nullptr) : Json(k.state)}, {"distance_m", Rounded(k.distance_m)},
                 {"false_safe", k.false_safe}, {"t_first_s", Rounded(k.t_first_s)},
                 {"t_worst_s", Rounded(k.t_worst_s)},
                 {"shift", Json::array({Rounded(k.shift.x()), Rounded(k.shift.y()), Rounded(k.shift.z())})}});
  return a;
}

Json ToJson(const std::optional<AfterFirstError>& after) {
  if (!after) return nullptr;
  return {{"t_s", Rounded(after->t_s)}, {"ticks", after->ticks}, {"hover_ticks", after->hover_ticks},
          {"drift_m", Rounded(after->drift_m)}, {"max_speed_after_1s_mps", Rounded(after->max_speed_after_1s_mps)}};
}

}  // namespace uavm::programs
