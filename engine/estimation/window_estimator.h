// window_estimator.h — The bank of window Kalman filters (thesis 3.3).
//
// Detections are queued as they arrive (AddDepthDetection, AddLidarDetection) and folded
// in by Step(), which the host calls at a fixed rate: predict every filter, link each
// detection to an estimate or start a new one (per estimation mode), update, then mark
// estimates safe, discard the doubtful and the lost, and choose the best. Storage is
// reserved up front; Step() does not allocate.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/window_geometry.h"
#include "engine/estimation/window_kalman_filter.h"
#include "engine/perception/window_detections.h"

namespace uavm {

// Thesis 3.3: which sensors feed the estimator and how new estimates start.
enum class EstimationMode : std::uint8_t {
  kRealsenseLidar,         // new estimates only from complete depth detections; LiDAR by Alg. 3
  kRealsenseLidarApriori,  // new estimates from partial depth detections + a-priori; LiDAR by Alg. 4
  kLidarApriori,           // LiDAR (Alg. 4) + a-priori only
};
const char* ToString(EstimationMode mode);  // "realsense+lidar", ...
std::optional<EstimationMode> ParseEstimationMode(const std::string& name);
// Whether LiDAR pairs come from a-priori widths (Alg. 4) rather than estimates (Alg. 3).
inline bool UsesApriori(EstimationMode m) { return m != EstimationMode::kRealsenseLidar; }

struct WindowEstimatorParams {
  double rate_hz = 20.0;  // how often Step() is called; Q and the step counts below are per step

  // eq. 3.27, per step: [cx, cy, cz (m^2), phi (rad^2), w, h (m^2)]. Small: windows do not
  // move, but the UAV's localisation drifts.
  std::array<double, 6> q = {1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5};
  // eq. 3.35: depth detections are noisy (sigma ~0.22 m, ~13 deg).
  std::array<double, 6> r_depth = {0.05, 0.05, 0.05, 0.05, 0.05, 0.05};
  // eq. 3.42: LiDAR edges are precise (sigma 5 cm, ~3 deg) but quantised by the beam spacing.
  std::array<double, 4> r_lidar = {0.0025, 0.0025, 0.0025, 0.0025};
  // Add each detection's edge quantisation variance (LidarWindowDetection::edge_var*) to
  // R_lidar; the thesis uses R_lidar alone.
  bool lidar_quantisation = true;
  // Initial covariance (thesis: identity).
  std::array<double, 6> p0 = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0};

  // eq. 3.28-3.30: plausible depth detections.
  double w_min = 0.5, w_max = 5.0;  // [m]
  double h_min = 0.3, h_max = 5.0;  // [m]
  double v_max = 0.3;               // |v_z| of the unit normal [-]

  // Linking (3.3.2).
  double d_depth_thr = 1.0;  // [m] 3D distance of depth detection centre to estimate centre
  double d_lidar_thr = 0.8;  // [m] 2D distance, a-priori modes
  double z_lidar_thr = 1.0;  // [m] altitude difference, a-priori modes

  // Choosing the a-priori window for an incomplete depth detection.
  double apriori_size_tol = 0.3;      // [m] seen width/height vs a-priori size
  double apriori_altitude_tol = 0.5;  // [m] seen edges vs a-priori window extent

  // Filtering of estimates.
  int k_safe = 20;                  // [steps] after this many LKF steps the estimate is judged
  double sigma2_max_safe = 0.005;   // [m^2] max var(cx), var(cy) to be marked safe
  int n_lost_max = 200;             // [steps] discard after this many steps without detection
  double sigma2_max_best = 0.002;   // [m^2] max var(cx), var(cy) to be the best estimate
  int n_min = 10;                   // [-] detections an estimate needs to be the best
  // [m] narrower estimates are never safe nor best: a SAFE window is one the UAV can fly
  // through (twice BumperParams::radius, and 0.05 m either side for tracking).
  double min_safe_width = 1.3;
  // [m] Estimates lower than this are never safe nor best. A LiDAR pair knows no altitude:
  // an estimate from pairs is each a-priori window of its (filtered) width, within
  // apriori_width_tol, whose opening one of its scan planes crossed; when that is several,
  // it keeps the part of their openings common to all (CommonAprioriOpening), which must
  // still pass the 0.45 m body with margins.
  double min_safe_height = 0.75;
  double apriori_width_tol = 0.1;  // [m] plus twice the filtered width's standard deviation
  // [m] A safe estimate that narrows more than this below min_safe_width or
  // min_safe_height is no longer safe (kept, judged again as it widens).
  double narrowed_margin = 0.1;
  // [m] A pair whose scan plane lay, at the window, further than this outside an a-priori
  // window's opening rules that window out: its plane would have met the wall above or
  // below it. The altitude's error and the plane's at the window, with a margin.
  double probe_altitude_tol = 0.2;
  // In realsense+lidar, LiDAR detections (Alg. 3) an estimate needs by k_safe to be
  // marked safe (the thesis: one). A stray pair linked once by Alg. 3 is no confirmation.
  // In every mode one of them must have been taken from outside the building: from
  // inside, an interior doorway at the window's altitude is a gap of the window's width
  // with free space behind it, which the LiDAR cannot tell from a window. An estimate
  // seen only from inside is kept (the exit finds the window it came in by among all
  // estimates) but not judged until the LiDAR sees it from outside.
  int min_lidar_detections = 5;

  int max_estimates = 32;        // live estimates; more are refused and counted
  int max_queued = 64;           // detections of each kind queued between steps
};

// One window estimate as published.
struct WindowEstimate {
  int id = -1;
  WindowState x = WindowState::Zero();
  WindowCovariance P = WindowCovariance::Identity();
  bool safe = false;
  int iterations = 0;              // LKF steps since initialisation
  int detections = 0;              // detections folded in, initialisation included
  int depth_detections = 0;
  int lidar_detections = 0;
  int lidar_detections_outside = 0;  // of those, taken from outside the building
  int steps_without_detection = 0;
  double last_correction_time = 0.0;  // [s] time of the last step that corrected it
  // [m] A LiDAR-only estimate that several a-priori windows of its width may be, sharing
  // too little height to be passable whichever it is: the band of altitudes from the
  // lowest of their sills to the highest of their lintels. Scans from altitudes in it
  // where only some of them are open tell them apart (probe_altitude_tol). NaN otherwise.
  double probe_lo = std::numeric_limits<double>::quiet_NaN();
  double probe_hi = std::numeric_limits<double>::quiet_NaN();

  WindowGeometry Geometry() const {
    WindowGeometry g;
    g.center = x.head<3>();
    g.yaw = x[kPhi];
    g.width = x[kWidth];
    g.height = x[kHeight];
    return g;
  }
};

// Why detections or estimates were dropped; counters only grow.
struct WindowEstimatorStats {
  std::uint64_t steps = 0;
  std::uint64_t depth_received = 0, lidar_received = 0;
  std::uint64_t depth_rejected_nonfinite = 0, lidar_rejected_nonfinite = 0;
  std::uint64_t depth_rejected_limits = 0;   // eq. 3.28-3.30
  std::uint64_t lidar_rejected_limits = 0;   // width outside [w_min, w_max]
  std::uint64_t depth_unlinked = 0;          // could not link nor start an estimate
  std::uint64_t lidar_unlinked = 0;
  std::uint64_t depth_ignored_mode = 0;      // depth detections in lidar+apriori mode
  std::uint64_t queue_overflow = 0;
  std::uint64_t estimates_created = 0;
  std::uint64_t estimates_refused_full = 0;
  std::uint64_t discarded_unsafe = 0;        // failed the k_safe test
  std::uint64_t discarded_lost = 0;          // no detection for n_lost_max steps
  std::uint64_t updates_failed = 0;          // numerically refused updates
};

class WindowEstimator {
 public:
  WindowEstimator(EstimationMode mode, const WindowEstimatorParams& params = {},
                  std::vector<AprioriWindow> apriori = {});

  // Queue detections (world frame) for the next Step(). Non-finite ones are refused.
  void AddDepthDetection(const DepthWindowDetection& d);
  void AddLidarDetection(const LidarWindowDetection& d);

  // One estimator iteration at time t [s] with the UAV at `uav` (world frame).
  void Step(const Eigen::Vector3d& uav, double t);

  // Forget all estimates (e.g. a new mission); counters are kept.
  void Reset();

  const std::vector<WindowEstimate>& estimates() const { return estimates_; }
  const WindowEstimate* Find(int id) const;
  // The best estimate after the last Step(), if any (thesis 3.3.2, last paragraph).
  const WindowEstimate* Best() const { return Find(best_id_); }
  int best_id() const { return best_id_; }

  EstimationMode mode() const { return mode_; }
  void set_mode(EstimationMode mode) { mode_ = mode; }
  const WindowEstimatorParams& params() const { return params_; }
  const std::vector<AprioriWindow>& apriori() const { return apriori_; }
  const WindowEstimatorStats& stats() const { return stats_; }

 private:
  struct Track {
    WindowEstimate estimate;
    WindowKalmanFilter filter;
    bool corrected_this_step = false;
    // While no depth measurement has given its altitude: the a-priori windows (bits of
    // apriori_, the first 32) whose openings the scan planes of its LiDAR pairs crossed,
    // and the one the first pair matched.
    std::uint32_t planes_crossed = 0;
    // For each a-priori window, the pairs whose plane ruled it out (probe_altitude_tol);
    // kRuledOut of them rule it out (one pair alone may be a stray: a wrong altitude is a
    // lintel flown into).
    std::array<std::uint8_t, 32> ruled_out{};
    int first_match = -1;
    // The a-priori windows its parts (LidarWindowDetection::part) were cut from: a part's
    // width is not its window's, and may be another a-priori window's.
    std::uint32_t cut_from = 0;
    // The a-priori windows that were candidates by width (within apriori_width_tol plus
    // twice the width's standard deviation) and then left that band: they come back only
    // within apriori_width_tol itself (the band's edge would otherwise make them flicker).
    std::uint32_t width_seen = 0, width_left = 0;
    bool altitude_measured = false;
    bool once_safe = false;  // marked safe once, then narrowed below passable
  };
  struct Pending {
    int track = -1;
    PartialMeasurement z;
    bool depth = false;
    bool outside = false;  // a LiDAR detection taken from outside the building
  };

  // The steps of Step(), in order.
  void Predict();
  void LinkDepthDetections(const Eigen::Vector3d& uav, double t);
  void LinkLidarDetections(double t);
  void UpdateTracks();
  void FilterTracks(int existing, double t);
  void Publish();

  int LinkDepth(const DepthWindowDetection& d) const;
  int LinkLidar(const LidarWindowDetection& d) const;
  bool InitFromDepth(const DepthWindowDetection& d, const Eigen::Vector3d& uav, double t);
  bool InitFromLidar(const LidarWindowDetection& d, double t);
  bool CreateTrack(const WindowState& x0, bool depth, double t);
  const AprioriWindow* MatchApriori(const DepthWindowDetection& d) const;
  std::uint32_t OpeningsNear(const LidarWindowDetection& d, double tol) const;
  void RuleOut(Track& tr, const LidarWindowDetection& d) const;
  static void NoteCutFrom(Track& tr, const LidarWindowDetection& d);
  static constexpr int kRuledOut = 3;
  void CommonAprioriOpening(Track& tr) const;
  void SelectBest(const Eigen::Vector3d& uav);

  EstimationMode mode_;
  WindowEstimatorParams params_;
  std::vector<AprioriWindow> apriori_;
  WindowState q_;
  WindowCovariance p0_;
  std::vector<DepthWindowDetection> depth_queue_;
  std::vector<LidarWindowDetection> lidar_queue_;
  std::vector<Track> tracks_;
  std::vector<WindowEstimate> estimates_;
  std::vector<Pending> pending_;
  int next_id_ = 0;
  int best_id_ = -1;
  WindowEstimatorStats stats_;
};

// The measurement vector of a depth detection (thesis 3.3.2, "Update by Depth
// Detection", steps 1-5). `ref` supplies h, w and (when no top/bottom edge is seen) phi
// for the states the detection alone cannot give. phi is in the detection's own
// convention (normal away from the UAV). Returns the rows that could be formed.
struct DepthMeasurementReference {
  double height = 0.0;
  double width = 0.0;
  std::optional<double> phi;  // normal direction, pointing away from the UAV
};
PartialMeasurement DepthMeasurement(const DepthWindowDetection& d,
                                    const DepthMeasurementReference& ref,
                                    const std::array<double, 6>& r_depth);

}  // namespace uavm
