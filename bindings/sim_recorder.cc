// sim_recorder.cc — Filling a FlightRecord from the simulator (see sim_recorder.h).
#include "bindings/sim_recorder.h"

#include <cmath>

#include "engine/common/angles.h"

namespace uavm {

namespace {

report::MapBox ToMap(const sim::Box& b) {
  report::MapBox m;
  m.center = b.center.head<2>();
  m.size = b.size.head<2>();
  m.yaw = b.yaw;
  m.z_min = b.center.z() - 0.5 * b.size.z();
  m.z_max = b.center.z() + 0.5 * b.size.z();
  return m;
}

}  // namespace

SimRecorder::SimRecorder(const sim::World& world, const sim::Simulator& simulator) {
  const sim::CompiledWorld& compiled = simulator.scene().compiled();
  for (std::size_t i = 0; i < compiled.solids.size(); ++i)
    if (compiled.solid_wall[i] >= 0) record_.walls.push_back(ToMap(compiled.solids[i]));
  for (const sim::Box& b : world.obstacles) record_.obstacles.push_back(ToMap(b));
  for (const sim::SmokeVolume& v : compiled.smoke) record_.smoke.push_back(ToMap(v.box));
  for (const sim::WorldWindow& w : compiled.windows) {
    report::MapWindow m;
    m.name = w.name;
    m.state = sim::ToString(w.state);
    m.center = w.geometry.center;
    m.yaw = w.geometry.yaw;
    m.width = w.geometry.width;
    m.height = w.geometry.height;
    record_.windows.push_back(m);
  }
}

void SimRecorder::OnScan(const PreparedScan& scan, const Pose& pose) {
  if (record_.returns.size() >= kMaxReturns) return;
  for (int i = 0; i < scan.size(); ++i) {
    if (!scan.HasReturn(i)) continue;
    const Eigen::Vector2d q = BodyToWorld2D(pose, scan.points[i]);
    const std::int64_t cx = static_cast<std::int64_t>(std::floor(q.x() / kReturnCell));
    const std::int64_t cy = static_cast<std::int64_t>(std::floor(q.y() / kReturnCell));
    if (seen_cells_.insert((cx << 32) ^ (cy & 0xffffffff)).second) record_.returns.push_back(q.cast<float>());
  }
}

void SimRecorder::OnLidarDetections(double t, const std::vector<LidarWindowDetection>& detections) {
  for (const LidarWindowDetection& d : detections) {
    const LidarMeasurement m = d.Measurement();
    report::DetectionSample s;
    s.t = t;
    s.source = report::DetectionSample::kLidar;
    s.cx = m.cx, s.cy = m.cy, s.phi = m.phi, s.w = m.w;
    s.cz = d.z;
    record_.detections.push_back(s);
  }
}

void SimRecorder::OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections) {
  for (const DepthWindowDetection& d : detections) {
    report::DetectionSample s;
    s.t = t;
    s.source = report::DetectionSample::kDepth;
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

void SimRecorder::Event(double t, const std::string& kind, const std::string& text, const Eigen::Vector3d& where) {
  if (record_.events.size() < 20000) record_.events.push_back({t, kind, text, where});
}

void SimRecorder::OnTick(const sim::Simulator& s, const WindowEstimator& estimator, const std::string& state,
                         const std::optional<sim::SimRangefinders>& rangefinders) {
  const double t = s.time();
  if (rangefinders) {
    report::AltitudeSample a;
    a.t = t;
    a.lower = rangefinders->lower;
    a.upper = rangefinders->upper;
    a.output = s.FilteredAltitude();
    a.truth = s.truth().position.z();
    record_.altitude.push_back(a);
  }
  const std::string mode = ToString(s.lidar_mode());
  if (mode != last_lidar_mode_) {
    record_.lidar_mode.push_back({t, mode});
    last_lidar_mode_ = mode;
  }
  if (!WantsState(t)) return;
  next_sample_ = t + kSamplePeriod;
  const std::string name = state.empty() ? "(mission has no M.state)" : state;
  int index = -1;
  for (std::size_t i = 0; i < record_.states.size() && index < 0; ++i)
    if (record_.states[i] == name) index = static_cast<int>(i);
  if (index < 0) {
    index = static_cast<int>(record_.states.size());
    record_.states.push_back(name);
  }
  record_.path.push_back({t, s.truth().position, s.EstimatedPose().position, index});
  for (const WindowEstimate& e : estimator.estimates()) {
    report::EstimateSample es;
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

report::FlightRecord SimRecorder::Finish(const sim::Simulator& s, const WindowEstimator& estimator, const std::vector<int>& used_estimates,
                                         std::vector<std::pair<std::string, std::string>> summary, std::string title) {
  report::FlightRecord r = record_;
  r.title = std::move(title);
  r.summary = std::move(summary);
  for (const sim::Collision& c : s.collisions()) r.events.push_back({c.time, "collision", "collision", c.position});
  std::sort(r.events.begin(), r.events.end(), [](const report::Event& a, const report::Event& b) { return a.t < b.t; });
  for (const WindowEstimate& e : estimator.estimates()) {
    report::FinalEstimate f;
    f.id = e.id;
    for (int k = 0; k < 6; ++k) f.x[k] = e.x[k];
    f.p_xy = e.P.topLeftCorner<2, 2>();
    f.safe = e.safe;
    f.best = e.id == estimator.best_id();
    r.final_estimates.push_back(f);
  }
  // The truth of each window flown through: the one nearest the estimate's last sample.
  for (int id : used_estimates) {
    report::UsedWindow u;
    u.estimate = id;
    for (auto it = r.estimates.rbegin(); it != r.estimates.rend(); ++it) {
      if (it->id != id) continue;
      const Eigen::Vector3d c(it->x[0], it->x[1], it->x[2]);
      double best = 1e9;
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

}  // namespace uavm
