// window_estimator.cc — Linking, initialisation, filtering and selection of window estimates.
#include "engine/estimation/window_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/angles.h"

namespace uavm {

const char* ToString(EstimationMode mode) {
  switch (mode) {
    case EstimationMode::kRealsenseLidar: return "realsense+lidar";
    case EstimationMode::kRealsenseLidarApriori: return "realsense+lidar+apriori";
    case EstimationMode::kLidarApriori: return "lidar+apriori";
  }
  return "unknown";
}

std::optional<EstimationMode> ParseEstimationMode(const std::string& name) {
  for (EstimationMode m : {EstimationMode::kRealsenseLidar, EstimationMode::kRealsenseLidarApriori,
                           EstimationMode::kLidarApriori}) {
    if (name == ToString(m)) return m;
  }
  return std::nullopt;
}

namespace {

Eigen::Vector2d Left2D(double phi) { return {-std::sin(phi), std::cos(phi)}; }

bool DetectionIsFinite(const DepthWindowDetection& d) {
  if (!d.center.allFinite() || !d.normal.allFinite() || !std::isfinite(d.width) ||
      !std::isfinite(d.height) || !std::isfinite(d.distance))
    return false;
  for (const auto& c : d.corners)
    if (!c.allFinite()) return false;
  return d.normal.head<2>().norm() > 1e-6;
}

// Detections see the normal pointing away from the UAV; an estimate keeps the normal of
// whoever started it. Flip a measured phi onto the estimate's convention (thesis 3.3.2:
// detections from inside are turned by 180 deg).
double AlignYaw(double phi_measured, double phi_estimate) {
  if (std::abs(AngleDifference(phi_measured, phi_estimate)) > 0.5 * kPi)
    return WrapAngle(phi_measured + kPi);
  return phi_measured;
}

void AlignMeasurementYaw(PartialMeasurement* z, double phi_estimate) {
  for (int i = 0; i < z->rows; ++i)
    if (z->state[i] == kPhi) z->value[i] = AlignYaw(z->value[i], phi_estimate);
}

}  // namespace

PartialMeasurement DepthMeasurement(const DepthWindowDetection& d,
                                    const DepthMeasurementReference& ref,
                                    const std::array<double, 6>& r) {
  PartialMeasurement z;
  const EdgeValidity& v = d.valid;
  const double phi_det = std::atan2(d.normal.y(), d.normal.x());  // eq. 3.33
  bool have_phi = false;
  // Step 1: a horizontal edge carries the orientation of the window plane.
  if (v.top || v.bottom) {
    z.Add(kPhi, phi_det, r[kPhi]);
    have_phi = true;
  }
  // Step 2: both horizontal edges give altitude and height.
  if (v.top && v.bottom) {
    z.Add(kCz, d.center.z(), r[kCz]);
    z.Add(kHeight, d.height, r[kHeight]);
  }
  // Step 3: both vertical edges give the horizontal position, orientation and width.
  if (v.left && v.right) {
    z.Add(kCx, d.center.x(), r[kCx]);
    z.Add(kCy, d.center.y(), r[kCy]);
    if (!have_phi) {
      z.Add(kPhi, phi_det, r[kPhi]);
      have_phi = true;
    }
    z.Add(kWidth, d.width, r[kWidth]);
  }
  using C = DepthWindowDetection::Corner;
  // Step 4: one horizontal edge and the known height give the centre altitude.
  if (!z.Has(kCz) && (v.top || v.bottom) && ref.height > 0.0) {
    const double cz = v.top ? 0.5 * (d.corners[C::kTopLeft].z() + d.corners[C::kTopRight].z()) -
                                  0.5 * ref.height
                            : 0.5 * (d.corners[C::kBottomLeft].z() + d.corners[C::kBottomRight].z()) +
                                  0.5 * ref.height;
    z.Add(kCz, cz, r[kCz]);
  }
  // Step 5: one vertical edge, the orientation and the known width give the centre.
  if (!z.Has(kCx) && (v.left || v.right) && ref.width > 0.0) {
    std::optional<double> phi = have_phi ? std::optional<double>(phi_det) : ref.phi;
    if (phi) {
      const Eigen::Vector2d left = Left2D(*phi);
      Eigen::Vector2d c;
      if (v.left) {
        const Eigen::Vector2d edge =
            0.5 * (d.corners[C::kTopLeft].head<2>() + d.corners[C::kBottomLeft].head<2>());
        c = edge - 0.5 * ref.width * left;
      } else {
        const Eigen::Vector2d edge =
            0.5 * (d.corners[C::kTopRight].head<2>() + d.corners[C::kBottomRight].head<2>());
        c = edge + 0.5 * ref.width * left;
      }
      z.Add(kCx, c.x(), r[kCx]);
      z.Add(kCy, c.y(), r[kCy]);
    }
  }
  return z;
}

WindowEstimator::WindowEstimator(EstimationMode mode, const WindowEstimatorParams& params,
                                 std::vector<AprioriWindow> apriori)
    : mode_(mode), params_(params), apriori_(std::move(apriori)) {
  for (int i = 0; i < 6; ++i) q_[i] = params_.q[i];
  p0_ = WindowCovariance::Zero();
  for (int i = 0; i < 6; ++i) p0_(i, i) = params_.p0[i];
  const int cap = std::max(1, params_.max_estimates);
  tracks_.reserve(cap);
  estimates_.reserve(cap);
  depth_queue_.reserve(std::max(1, params_.max_queued));
  lidar_queue_.reserve(std::max(1, params_.max_queued));
  pending_.reserve(2 * std::max(1, params_.max_queued));
}

void WindowEstimator::Reset() {
  tracks_.clear();
  estimates_.clear();
  depth_queue_.clear();
  lidar_queue_.clear();
  best_id_ = -1;
}

const WindowEstimate* WindowEstimator::Find(int id) const {
  if (id < 0) return nullptr;
  for (const WindowEstimate& e : estimates_)
    if (e.id == id) return &e;
  return nullptr;
}

void WindowEstimator::AddDepthDetection(const DepthWindowDetection& d) {
  ++stats_.depth_received;
  if (!DetectionIsFinite(d)) {
    ++stats_.depth_rejected_nonfinite;
    return;
  }
  if (static_cast<int>(depth_queue_.size()) >= params_.max_queued) {
    ++stats_.queue_overflow;
    return;
  }
  depth_queue_.push_back(d);
}

void WindowEstimator::AddLidarDetection(const LidarWindowDetection& d) {
  ++stats_.lidar_received;
  if (!d.e1.allFinite() || !d.e2.allFinite() || !std::isfinite(d.z) || (d.e1 - d.e2).norm() < 1e-6) {
    ++stats_.lidar_rejected_nonfinite;
    return;
  }
  if (static_cast<int>(lidar_queue_.size()) >= params_.max_queued) {
    ++stats_.queue_overflow;
    return;
  }
  lidar_queue_.push_back(d);
}

int WindowEstimator::LinkDepth(const DepthWindowDetection& d) const {
  int best = -1;
  double best_dist = params_.d_depth_thr;
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i) {
    const double dist = (tracks_[i].filter.x().head<3>() - d.center).norm();
    if (dist < best_dist) {
      best_dist = dist;
      best = i;
    }
  }
  return best;
}

int WindowEstimator::LinkLidar(const LidarWindowDetection& d) const {
  if (!UsesApriori(mode_)) {
    for (int i = 0; i < static_cast<int>(tracks_.size()); ++i)
      if (tracks_[i].estimate.id == d.estimate_id) return i;
    return -1;
  }
  const LidarMeasurement m = d.Measurement();
  int best = -1;
  double best_dist = params_.d_lidar_thr;
  for (int i = 0; i < static_cast<int>(tracks_.size()); ++i) {
    const WindowState& x = tracks_[i].filter.x();
    if (!(std::abs(x[kCz] - d.z) < params_.z_lidar_thr)) continue;
    const double dx = x[kCx] - m.cx, dy = x[kCy] - m.cy;
    const double dist = std::sqrt(dx * dx + dy * dy);
    if (dist < best_dist) {
      best_dist = dist;
      best = i;
    }
  }
  return best;
}

const AprioriWindow* WindowEstimator::MatchApriori(const DepthWindowDetection& d) const {
  using C = DepthWindowDetection::Corner;
  const double z_top = 0.5 * (d.corners[C::kTopLeft].z() + d.corners[C::kTopRight].z());
  const double z_bottom = 0.5 * (d.corners[C::kBottomLeft].z() + d.corners[C::kBottomRight].z());
  const AprioriWindow* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const AprioriWindow& a : apriori_) {
    const double tol = params_.apriori_size_tol;
    const double top = a.altitude + 0.5 * a.height, bottom = a.altitude - 0.5 * a.height;
    // What was seen must fit inside the a-priori window (seen edges at its edges).
    if (d.valid.left && d.valid.right && std::abs(d.width - a.width) > tol) continue;
    if (d.valid.top && d.valid.bottom && std::abs(d.height - a.height) > tol) continue;
    if (d.width > a.width + tol || d.height > a.height + tol) continue;
    const double ztol = params_.apriori_altitude_tol;
    if (d.valid.top && std::abs(z_top - top) > ztol) continue;
    if (d.valid.bottom && std::abs(z_bottom - bottom) > ztol) continue;
    if (z_top > top + ztol || z_bottom < bottom - ztol) continue;
    const double cost = std::abs(d.center.z() - a.altitude) + std::abs(d.width - a.width) * (d.valid.left && d.valid.right);
    if (cost < best_cost) {
      best_cost = cost;
      best = &a;
    }
  }
  return best;
}

bool WindowEstimator::CreateTrack(const WindowState& x0, bool depth, double t) {
  if (static_cast<int>(tracks_.size()) >= params_.max_estimates) {
    ++stats_.estimates_refused_full;
    return false;
  }
  if (!x0.allFinite()) return false;
  Track tr;
  tr.filter.Initialize(x0, p0_);
  tr.estimate.id = next_id_++;
  tr.estimate.detections = 1;
  tr.estimate.depth_detections = depth ? 1 : 0;
  tr.estimate.lidar_detections = depth ? 0 : 1;
  tr.estimate.last_correction_time = t;
  tr.corrected_this_step = true;
  // A depth detection saw the window's extent (or matched one a-priori window by it).
  tr.altitude_measured = depth;
  tracks_.push_back(tr);
  ++stats_.estimates_created;
  return true;
}

bool WindowEstimator::InitFromDepth(const DepthWindowDetection& d, const Eigen::Vector3d& uav,
                                    double t) {
  (void)uav;
  const double phi = std::atan2(d.normal.y(), d.normal.x());
  if (d.valid.All()) {
    WindowState x0;
    x0 << d.center.x(), d.center.y(), d.center.z(), phi, d.width, d.height;
    return CreateTrack(x0, true, t);
  }
  if (mode_ != EstimationMode::kRealsenseLidarApriori) return false;
  // Incomplete detection + a-priori size and altitude, by the same steps as a partial
  // update; step 5 needs phi from the detection itself (no a-priori orientation).
  const AprioriWindow* a = MatchApriori(d);
  if (!a) return false;
  DepthMeasurementReference ref{a->height, a->width, std::nullopt};
  const PartialMeasurement z = DepthMeasurement(d, ref, params_.r_depth);
  if (!z.Has(kCx) || !z.Has(kCy) || !z.Has(kPhi)) return false;
  WindowState x0;
  x0 << z.Get(kCx), z.Get(kCy), z.Has(kCz) ? z.Get(kCz) : a->altitude, z.Get(kPhi),
      z.Has(kWidth) ? z.Get(kWidth) : a->width, z.Has(kHeight) ? z.Get(kHeight) : a->height;
  return CreateTrack(x0, true, t);
}

bool WindowEstimator::InitFromLidar(const LidarWindowDetection& d, double t) {
  if (d.apriori_index < 0 || d.apriori_index >= static_cast<int>(apriori_.size())) return false;
  // A pair that fits several a-priori windows at different altitudes (altitude_ambiguous)
  // starts an estimate too: CommonAprioriOpening keeps the part of the openings common to
  // all of them, passable whichever it is, or not safe when too little is common.
  const AprioriWindow& a = apriori_[d.apriori_index];
  const LidarMeasurement m = d.Measurement();
  WindowState x0;
  // The detected width, not the a-priori one, starts the estimate (thesis 3.3.2).
  x0 << m.cx, m.cy, a.altitude, m.phi, m.w, a.height;
  if (!CreateTrack(x0, false, t)) return false;
  tracks_.back().estimate.lidar_detections_outside = d.inside ? 0 : 1;
  tracks_.back().planes_crossed = OpeningsNear(d, params_.apriori_altitude_tol);
  RuleOut(tracks_.back(), d);
  NoteCutFrom(tracks_.back(), d);
  tracks_.back().first_match = d.apriori_index;
  CommonAprioriOpening(tracks_.back());
  return true;
}

// The a-priori windows (bits of the first 32) whose openings reach to within `tol` of the
// pair's scan plane where it met the window (scan_z): with apriori_altitude_tol, those the
// plane crosses (eq. 3.12); with probe_altitude_tol, those it did not show a wall.
std::uint32_t WindowEstimator::OpeningsNear(const LidarWindowDetection& d, double tol) const {
  std::uint32_t near = 0;
  const int n = std::min<int>(32, static_cast<int>(apriori_.size()));
  for (int k = 0; k < n; ++k) {
    const AprioriWindow& a = apriori_[k];
    if (std::abs(d.scan_z - a.altitude) < 0.5 * a.height + tol) near |= 1u << k;
  }
  return near;
}

void WindowEstimator::RuleOut(Track& tr, const LidarWindowDetection& d) const {
  const std::uint32_t within = OpeningsNear(d, params_.probe_altitude_tol);
  const int n = std::min<int>(32, static_cast<int>(apriori_.size()));
  for (int k = 0; k < n; ++k)
    if (!(within & (1u << k)) && tr.ruled_out[k] < 255) ++tr.ruled_out[k];
}

void WindowEstimator::NoteCutFrom(Track& tr, const LidarWindowDetection& d) {
  if (d.part && d.apriori_index >= 0 && d.apriori_index < 32) tr.cut_from |= 1u << d.apriori_index;
}

// A LiDAR-only estimate's altitude and height, after every step: the a-priori windows of
// its filtered width (within apriori_width_tol) whose openings its planes crossed — else
// the one its first pair matched — and of those the part of the openings common to all,
// passable whichever it is. Alg. 4 matches one pair at a time: a corner window's first
// pair, measured wide from a plane tilted by the UAV's pitch, matched a window 0.65 m
// higher than the real one, and the UAV flew into the lintel; the filtered width soon
// told them apart. Below min_safe_height the estimate is not passable (FilterTracks,
// SelectBest).
void WindowEstimator::CommonAprioriOpening(Track& tr) const {
  if (tr.altitude_measured) return;
  const int n = std::min<int>(32, static_cast<int>(apriori_.size()));
  const double w = tr.filter.x()[kWidth];
  // Within the tolerance plus twice the filtered width's standard deviation: after two
  // pairs, 2.16 and 1.99 m, the width was 1.99 m and its filter knew it to +-0.07 m; taken
  // as the 2.01 m a-priori window's, the estimate was safe at that window's altitude, 0.76 m
  // below the 2.16 m one it was (generated interior 8). While the width cannot tell two
  // windows apart, both are candidates.
  const double width_tol = params_.apriori_width_tol + 2.0 * std::sqrt(std::max(0.0, tr.filter.P()(kWidth, kWidth)));
  // A window whose width left that band is back only within apriori_width_tol: a 1.39 m
  // window 0.12 m from a 1.27 m a-priori one, at the band's edge, had it in and out at
  // every other step; safe, then narrowed, the flythrough gave up (generated divided 1).
  std::uint32_t candidates = 0;
  for (int k = 0; k < n; ++k) {
    const std::uint32_t bit = 1u << k;
    if (!(tr.planes_crossed & bit)) continue;
    const double dw = std::abs(w - apriori_[k].width);
    const bool near = (tr.width_left & bit) ? dw < params_.apriori_width_tol : dw < width_tol;
    if (near) {
      candidates |= bit;
      tr.width_seen |= bit;
    } else if (tr.width_seen & bit) {
      tr.width_left |= bit;
    }
  }
  // A part of a wider opening (an obstacle close behind it) is of the window it was cut
  // from, whatever its width fits: the 1.5-1.6 m free part of a 2.28 m window fitted a
  // 1.59 m a-priori window 0.76 m lower, and the estimate, safe, moved to 0.08 m above the
  // real sill (generated obstacle_behind 60). Both stay candidates until planes rule one out.
  candidates |= tr.cut_from;
  // Those a plane ruled out are not it (a plane between one's lintel and another's saw
  // the window), unless that leaves none: then the planes disagree and all stay.
  std::uint32_t standing = 0;
  for (int k = 0; k < n; ++k)
    if (tr.ruled_out[k] < kRuledOut) standing |= 1u << k;
  if (candidates & standing) candidates &= standing;
  if (candidates == 0 && tr.first_match >= 0 && tr.first_match < n) candidates = 1u << tr.first_match;
  tr.estimate.probe_lo = tr.estimate.probe_hi = std::numeric_limits<double>::quiet_NaN();
  if (candidates == 0) return;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    if (!(candidates & (1u << k))) continue;
    lo = std::max(lo, apriori_[k].altitude - 0.5 * apriori_[k].height);
    hi = std::min(hi, apriori_[k].altitude + 0.5 * apriori_[k].height);
  }
  tr.filter.Assign(kCz, 0.5 * (lo + hi));
  tr.filter.Assign(kHeight, std::max(0.0, hi - lo));
  // Marked safe before a pair revealed the other window: no longer known passable.
  if (!(hi - lo >= params_.min_safe_height)) {
    tr.estimate.safe = false;
    if (candidates & (candidates - 1)) {  // several: the band a probe may scan from
      double band_lo = std::numeric_limits<double>::infinity(), band_hi = -band_lo;
      for (int k = 0; k < n; ++k) {
        if (!(candidates & (1u << k))) continue;
        band_lo = std::min(band_lo, apriori_[k].altitude - 0.5 * apriori_[k].height);
        band_hi = std::max(band_hi, apriori_[k].altitude + 0.5 * apriori_[k].height);
      }
      tr.estimate.probe_lo = band_lo;
      tr.estimate.probe_hi = band_hi;
    }
  }
}

// One estimator step (3.3): predict every filter (eq. 3.18-3.19), link the queued
// detections to estimates or start new ones, update (eq. 3.20-3.24 with the stacked
// eq. 3.43-3.45), then mark safe, discard (3.3.2, "Filtering of Estimates") and choose
// the best.
void WindowEstimator::Step(const Eigen::Vector3d& uav, double t) {
  ++stats_.steps;
  Predict();
  const int existing = static_cast<int>(tracks_.size());
  pending_.clear();
  LinkDepthDetections(uav, t);
  LinkLidarDetections(t);
  depth_queue_.clear();
  lidar_queue_.clear();
  UpdateTracks();
  for (Track& tr : tracks_) CommonAprioriOpening(tr);
  FilterTracks(existing, t);
  Publish();
  SelectBest(uav);
}

void WindowEstimator::Predict() {
  for (Track& tr : tracks_) {
    tr.filter.Predict(q_);
    tr.corrected_this_step = false;
  }
}

// Depth detections: the limits of eq. 3.28-3.30, linking by 3D distance, new estimates
// per mode, and the measurement from the valid edges (Fig. 3.7).
void WindowEstimator::LinkDepthDetections(const Eigen::Vector3d& uav, double t) {
  const bool uav_ok = uav.allFinite();
  for (const DepthWindowDetection& d : depth_queue_) {
    if (mode_ == EstimationMode::kLidarApriori) {  // this mode uses the LiDAR only
      ++stats_.depth_ignored_mode;
      continue;
    }
    const bool plausible = (!(d.valid.left && d.valid.right) ||
                            (params_.w_min < d.width && d.width < params_.w_max)) &&
                           (!(d.valid.top && d.valid.bottom) ||
                            (params_.h_min < d.height && d.height < params_.h_max)) &&
                           std::abs(d.normal.normalized().z()) < params_.v_max;
    if (!plausible) {
      ++stats_.depth_rejected_limits;
      continue;
    }
    const int k = LinkDepth(d);
    if (k < 0) {
      if (!InitFromDepth(d, uav, t)) ++stats_.depth_unlinked;
      continue;
    }
    const WindowState& x = tracks_[k].filter.x();
    DepthMeasurementReference ref{x[kHeight], x[kWidth], std::nullopt};
    if (uav_ok) {
      // The estimate's normal in the detection's convention: away from the UAV.
      const Eigen::Vector2d to_window = x.head<2>() - uav.head<2>();
      const Eigen::Vector2d n(std::cos(x[kPhi]), std::sin(x[kPhi]));
      ref.phi = n.dot(to_window) >= 0.0 ? x[kPhi] : WrapAngle(x[kPhi] + kPi);
    }
    Pending p;
    p.track = k;
    p.depth = true;
    p.z = DepthMeasurement(d, ref, params_.r_depth);
    AlignMeasurementYaw(&p.z, x[kPhi]);
    if (p.z.rows > 0) pending_.push_back(p);
  }
}

// LiDAR detections: the width limits, linking (Alg. 3's estimate, or by 2D distance and
// altitude), new estimates in lidar+apriori, and z_lidar of eq. 3.36-3.40.
void WindowEstimator::LinkLidarDetections(double t) {
  for (const LidarWindowDetection& d : lidar_queue_) {
    const LidarMeasurement m = d.Measurement();
    if (!(params_.w_min < m.w && m.w < params_.w_max)) {
      ++stats_.lidar_rejected_limits;
      continue;
    }
    const int k = LinkLidar(d);
    if (k < 0) {
      const bool created = mode_ == EstimationMode::kLidarApriori && InitFromLidar(d, t);
      if (!created) ++stats_.lidar_unlinked;
      continue;
    }
    if (UsesApriori(mode_)) {
      tracks_[k].planes_crossed |= OpeningsNear(d, params_.apriori_altitude_tol);
      RuleOut(tracks_[k], d);
      NoteCutFrom(tracks_[k], d);
    }
    Pending p;
    p.track = k;
    p.depth = false;
    p.outside = !d.inside;
    const double phi = AlignYaw(m.phi, tracks_[k].filter.x()[kPhi]);
    // R_lidar (eq. 3.42) plus the edges' quantisation, propagated through eq. 3.37-3.40:
    // a window seen at grazing incidence or from far away counts for less.
    const double q = params_.lidar_quantisation ? d.edge_var1 + d.edge_var2 : 0.0;
    p.z.Add(kCx, m.cx, params_.r_lidar[0] + 0.25 * q);
    p.z.Add(kCy, m.cy, params_.r_lidar[1] + 0.25 * q);
    p.z.Add(kPhi, phi, params_.r_lidar[2] + q / std::max(m.w * m.w, 0.25));
    p.z.Add(kWidth, m.w, params_.r_lidar[3] + q);
    pending_.push_back(p);
  }
}

// Per estimate: the first depth and the first LiDAR measurement in one stacked update
// (eq. 3.43-3.45), further ones sequentially (thesis: "performed several times").
void WindowEstimator::UpdateTracks() {
  for (int k = 0; k < static_cast<int>(tracks_.size()); ++k) {
    Track& tr = tracks_[k];
    int first_depth = -1, first_lidar = -1;
    for (int i = 0; i < static_cast<int>(pending_.size()); ++i) {
      if (pending_[i].track != k) continue;
      if (pending_[i].depth && first_depth < 0) first_depth = i;
      if (!pending_[i].depth && first_lidar < 0) first_lidar = i;
    }
    auto apply = [&](const PartialMeasurement& z, int depth_count, int lidar_count, bool outside) {
      if (tr.filter.Update(z)) {
        tr.corrected_this_step = true;
        if (z.Has(kCz)) tr.altitude_measured = true;
        tr.estimate.detections += depth_count + lidar_count;
        tr.estimate.depth_detections += depth_count;
        tr.estimate.lidar_detections += lidar_count;
        if (outside) tr.estimate.lidar_detections_outside += lidar_count;
      } else {
        ++stats_.updates_failed;
      }
    };
    if (first_depth >= 0 && first_lidar >= 0) {
      PartialMeasurement both = pending_[first_depth].z;
      both.Append(pending_[first_lidar].z);
      apply(both, 1, 1, pending_[first_lidar].outside);
    } else if (first_depth >= 0) {
      apply(pending_[first_depth].z, 1, 0, false);
    } else if (first_lidar >= 0) {
      apply(pending_[first_lidar].z, 0, 1, pending_[first_lidar].outside);
    }
    for (int i = 0; i < static_cast<int>(pending_.size()); ++i) {
      if (pending_[i].track != k || i == first_depth || i == first_lidar) continue;
      apply(pending_[i].z, pending_[i].depth ? 1 : 0, pending_[i].depth ? 0 : 1, pending_[i].outside);
    }
  }
}

// Bookkeeping, then the safe test at k_safe and the lost test (3.3.2, "Filtering").
// `existing`: the estimates that were there before this step (new ones are not aged).
void WindowEstimator::FilterTracks(int existing, double t) {
  const bool needs_lidar = mode_ != EstimationMode::kLidarApriori;
  for (int k = static_cast<int>(tracks_.size()) - 1; k >= 0; --k) {
    Track& tr = tracks_[k];
    WindowEstimate& e = tr.estimate;
    if (k < existing) ++e.iterations;
    if (tr.corrected_this_step) {
      e.steps_without_detection = 0;
      e.last_correction_time = t;
    } else {
      ++e.steps_without_detection;
    }
    bool discard = false;
    // Narrowed below what the UAV passes since it was marked: no longer safe (the depth
    // camera, looking into a smoke-filled room, shrank the university's window to 0.39 m
    // at the lintel; flown at that centre, the UAV hit the lintel). Kept while it may
    // widen again, not discarded as one that never was.
    // Hysteresis (narrowed_margin): a 1.31 m window measured 1.29 m in the opening is the
    // noise of its edges, and the passage must not turn back for it.
    const bool passable_now = tr.filter.x()[kWidth] >= params_.min_safe_width - params_.narrowed_margin &&
                              tr.filter.x()[kHeight] >= params_.min_safe_height - params_.narrowed_margin;
    if (e.safe && !passable_now) {
      e.safe = false;
      tr.once_safe = true;
    }
    // Seen only from inside: a window or an interior doorway; not judged until the LiDAR
    // sees it from outside (min_lidar_detections), lost as any other after n_lost_max.
    const bool judged = e.lidar_detections_outside > 0 || !(e.lidar_detections > 0);
    if (!e.safe && e.iterations > params_.k_safe && judged) {
      const WindowCovariance& p = tr.filter.P();
      const bool converged = p(kCx, kCx) < params_.sigma2_max_safe && p(kCy, kCy) < params_.sigma2_max_safe;
      // Alg. 3 links any pair near an estimate's corners; the a-priori modes' pairs match
      // a known width, one of them is confirmation enough (the desert hut's entrance is
      // seen by Alg. 4 only from within ~3.3 m).
      const int lidar_needed = mode_ == EstimationMode::kRealsenseLidar ? std::max(1, params_.min_lidar_detections) : 1;
      const bool seen_by_lidar = !needs_lidar || e.lidar_detections >= lidar_needed;
      const bool passable =
          tr.filter.x()[kWidth] >= params_.min_safe_width && tr.filter.x()[kHeight] >= params_.min_safe_height;
      if (converged && seen_by_lidar && passable) {
        e.safe = true;
      } else if (std::isfinite(e.probe_lo) || tr.once_safe) {
        // Several a-priori windows it may be: kept, not safe, until scans from a probing
        // altitude tell which (or it is lost); discarded, it came back at the next pair
        // with nothing of what its planes had ruled out. Or it was safe and narrowed.
      } else {
        discard = true;
        ++stats_.discarded_unsafe;
      }
    }
    if (!discard && e.steps_without_detection > params_.n_lost_max) {
      discard = true;
      ++stats_.discarded_lost;
    }
    if (discard) tracks_.erase(tracks_.begin() + k);
  }
}

// The estimates as the world sees them (ctx.windows, the LCM output).
void WindowEstimator::Publish() {
  estimates_.clear();
  for (Track& tr : tracks_) {
    tr.estimate.x = tr.filter.x();
    tr.estimate.P = tr.filter.P();
    estimates_.push_back(tr.estimate);
  }
}

void WindowEstimator::SelectBest(const Eigen::Vector3d& uav) {
  best_id_ = -1;
  if (!uav.allFinite()) return;
  double best_dist = std::numeric_limits<double>::infinity();
  for (const WindowEstimate& e : estimates_) {
    if (!e.safe || e.detections <= params_.n_min) continue;
    // shrunk below passable since it was marked
    if (!(e.x[kWidth] >= params_.min_safe_width && e.x[kHeight] >= params_.min_safe_height)) continue;
    if (!(e.P(kCx, kCx) < params_.sigma2_max_best && e.P(kCy, kCy) < params_.sigma2_max_best)) continue;
    const double dist = (e.x.head<3>() - uav).norm();
    if (dist < best_dist) {
      best_dist = dist;
      best_id_ = e.id;
    }
  }
}

}  // namespace uavm
