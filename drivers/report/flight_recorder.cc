// flight_recorder.cc — Filling a FlightRecord (see flight_recorder.h).
#include "drivers/report/flight_recorder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drivers/report/logged_map.h"

namespace uavm::report {

void FlightRecorder::SetWorld(std::vector<MapBox> walls, std::vector<MapBox> obstacles, std::vector<MapBox> smoke,
                              std::vector<MapWindow> windows) {
  record_.walls = std::move(walls);
  record_.obstacles = std::move(obstacles);
  record_.smoke = std::move(smoke);
  record_.windows = std::move(windows);
}

void FlightRecorder::OnScan(const PreparedScan& scan, const Pose& pose) {
  if (record_.returns.size() >= kMaxReturns) return;
  const BodyToWorld2DTransform to_world(pose);
  for (int i = 0; i < scan.size(); ++i) {
    if (!scan.HasReturn(i)) continue;
    const Eigen::Vector2d q = to_world(scan.points[i]);
    const std::int64_t cx = static_cast<std::int64_t>(std::floor(q.x() / kReturnCell));
    const std::int64_t cy = static_cast<std::int64_t>(std::floor(q.y() / kReturnCell));
    if (seen_cells_.insert(static_cast<std::int64_t>((static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy))).second) record_.returns.push_back(q.cast<float>());
  }
}

void FlightRecorder::OnLidarDetections(double t, const std::vector<LidarWindowDetection>& detections) {
  for (const LidarWindowDetection& d : detections) {
    const LidarMeasurement m = d.Measurement();
    DetectionSample s;
    s.t = t;
    s.source = DetectionSample::kLidar;
    s.cx = m.cx, s.cy = m.cy, s.phi = m.phi, s.w = m.w;
    s.cz = d.z;
    record_.detections.push_back(s);
  }
}

void FlightRecorder::OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections) {
  for (const DepthWindowDetection& d : detections) {
    DetectionSample s;
    s.t = t;
    s.source = DetectionSample::kDepth;
    s.cx = d.center.x(), s.cy = d.center.y(), s.cz = d.center.z();
    s.phi = std::atan2(d.normal.y(), d.normal.x());
    s.has_z = d.valid.top && d.valid.bottom;
    s.has_h = s.has_z;
    s.w = d.valid.left && d.valid.right ? d.width : std::numeric_limits<double>::quiet_NaN();
    s.h = d.height;
    s.valid = {d.valid.top, d.valid.left, d.valid.right, d.valid.bottom};
    record_.detections.push_back(s);
  }
}

void FlightRecorder::Event(double t, const std::string& kind, const std::string& text, const Eigen::Vector3d& where) {
  if (record_.events.size() < 20000) record_.events.push_back({t, kind, text, where});
}

void FlightRecorder::OnAltitude(double t, double lower, double upper, double output, double truth) {
  record_.altitude.push_back({t, lower, upper, output, truth});
}

void FlightRecorder::OnLidarMode(double t, const std::string& mode) {
  if (record_.lidar_mode.empty() || record_.lidar_mode.back().second != mode) record_.lidar_mode.push_back({t, mode});
}

void FlightRecorder::OnCommand(const MissionCommand& command, double yaw, double altitude) {
  extras_.yaw = yaw;
  extras_.altitude = altitude;
  extras_.reference = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  switch (command.kind) {
    case MissionCommand::Kind::kTrajectory:
      extras_.command = "trajectory";
      if (!command.trajectory.empty()) {
        const TrajectoryPoint& p = command.trajectory.points[0];
        extras_.reference = {p.x, p.y, p.z};
      }
      break;
    case MissionCommand::Kind::kHover: extras_.command = "hover"; break;
    case MissionCommand::Kind::kNone: extras_.command = "none"; break;
  }
}

void FlightRecorder::UsedWindow(int id) {
  if (id >= 0 && std::find(used_.begin(), used_.end(), id) == used_.end()) used_.push_back(id);
}

void FlightRecorder::OnSample(double t, const Eigen::Vector3d& truth, const Eigen::Vector3d& estimate,
                              const std::string& state, const WindowEstimator& estimator) {
  next_sample_ = t + kSamplePeriod;
  const std::string name = state.empty() ? "(mission has no M.state)" : state;
  int index = -1;
  for (std::size_t i = 0; i < record_.states.size() && index < 0; ++i)
    if (record_.states[i] == name) index = static_cast<int>(i);
  if (index < 0) {
    index = static_cast<int>(record_.states.size());
    record_.states.push_back(name);
  }
  PathSample sample = extras_;
  sample.t = t, sample.truth = truth, sample.estimate = estimate, sample.state = index;
  record_.path.push_back(sample);
  for (const WindowEstimate& e : estimator.estimates()) {
    EstimateSample es;
    es.t = t;
    es.id = e.id;
    for (int k = 0; k < 6; ++k) {
      es.x[k] = e.x[k];
      es.var[k] = e.P(k, k);
    }
    es.safe = e.safe;
    record_.estimates.push_back(es);
  }
}

FlightRecord FlightRecorder::Finish(const WindowEstimator& estimator, std::vector<std::pair<std::string, std::string>> summary,
                                    std::string title) const {
  FlightRecord r = record_;
  r.title = std::move(title);
  r.summary = std::move(summary);
  std::stable_sort(r.events.begin(), r.events.end(), [](const report::Event& a, const report::Event& b) { return a.t < b.t; });
  r.exploration_map = LoggedMapFromEvents(r.events);
  for (const WindowEstimate& e : estimator.estimates()) {
    FinalEstimate f;
    f.id = e.id;
    for (int k = 0; k < 6; ++k) f.x[k] = e.x[k];
    f.p_xy = e.P.topLeftCorner<2, 2>();
    f.safe = e.safe;
    f.best = e.id == estimator.best_id();
    r.final_estimates.push_back(f);
  }
  // The truth of each window flown through: the one nearest the estimate's last sample.
  for (int id : used_) {
    report::UsedWindow u;
    u.estimate = id;
    for (auto it = r.estimates.rbegin(); it != r.estimates.rend(); ++it) {
      if (it->id != id) continue;
      const Eigen::Vector3d c(it->x[0], it->x[1], it->x[2]);
      double best = 1.5;  // no truth nearer than this: none
      for (std::size_t i = 0; i < r.windows.size(); ++i) {
        const double d = (r.windows[i].center - c).norm();
        if (d < best) best = d, u.window = static_cast<int>(i);
      }
      break;
    }
    r.used.push_back(u);
  }
  return r;
}

}  // namespace uavm::report
