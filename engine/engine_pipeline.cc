// engine_pipeline.cc — Feeding detections to the estimator per estimation mode.
#include "engine/engine_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

LidarScanContext FlightScanContext(const Pose& pose, bool inside, std::optional<double> building_direction,
                                   bool sees_black, const std::vector<Eigen::Vector3d>* verified_open) {
  LidarScanContext ctx;
  ctx.uav = pose;
  ctx.inside = inside;
  ctx.building_direction = building_direction;
  // What a gap without returns says depends on the mode and the place: the stability
  // mode never sees black; the sensitivity mode outside is blinded by every sunlit
  // surface and sees black only to black_range. Only inside, in the sensitivity mode, is
  // "no return" within black_range a look at empty space (the detector checks the range).
  ctx.black_invisible = !sees_black || !inside;
  ctx.verified_open = verified_open;
  return ctx;
}

void FilterFlightDetections(const LidarWindowDetector& lidar, const Pose& pose, bool inside, bool sees_black,
                            bool standalone, const std::vector<Eigen::Vector3d>& verified_open,
                            const OpeningCheckParams& opening, std::vector<LidarWindowDetection>* dets,
                            std::vector<LidarWindowDetection>* gaps, std::vector<LidarWindowDetection>* scratch,
                            OpeningCheckStats* opening_stats, std::uint64_t* seen_through,
                            const std::vector<EstimateForLinking>* estimates) {
  const LidarDetectorParams& lp = lidar.params();
  SpaceIsEmptyThresholds space{lp.f_max, lp.d_beyond_outside, lp.d_empty, lp.f_min_finite};
  // How far this scan vouches for "no return = nothing there": to black_range in the
  // sensitivity mode inside; nowhere in a scan blind to black or sunlit surfaces, unless
  // the gap was verified open (a window onto smoke). Alg. 4's line 10 refuses only gaps
  // with few returns in all; Alg. 3 has none and linked a black cover's empty gap to an
  // estimate the depth camera had started; and a part of an opening (between returns
  // inside it) must be seen open on its own (CheckOpening).
  const bool sees_black_here = inside && sees_black;
  auto verified = [&](const LidarWindowDetection& d) {
    const Eigen::Vector2d c = 0.5 * (d.e1 + d.e2);
    for (const Eigen::Vector3d& v : verified_open)
      if ((c - v.head<2>()).norm() < lp.d_verified && std::abs(v.z() - d.z) < 0.5) return true;
    return false;
  };
  // Outside, the sensitivity mode sees black only to black_range: beyond it a black cover
  // returns nothing, and the white reveals of its recess, seen at a slant, read as depth
  // behind the window line (the looks of the search made covers SAFE so). Its detections
  // there are no evidence of an opening; the stability scans' are, and a look from nearer.
  const bool sensitivity_outside = !inside && sees_black;
  auto beyond_black_range = [&](const LidarWindowDetection& d) {
    const Eigen::Vector2d o = pose.position.head<2>();
    return std::max((d.e1 - o).norm(), (d.e2 - o).norm()) > lp.black_range;
  };
  scratch->clear();
  for (const LidarWindowDetection& d : *dets) {
    if (sensitivity_outside && beyond_black_range(d)) continue;
    space.black_reach = sees_black_here ? lp.black_range
                        : verified(d)     ? std::numeric_limits<double>::infinity()
                                          : 0.0;
    CheckOpening(lidar.scan(), pose, inside, d, opening, space, scratch, opening_stats);
  }
  gaps->clear();
  if (standalone) gaps->assign(lidar.dark_gaps().begin(), lidar.dark_gaps().end());
  if (!inside) {
    // Against everything the detector saw in this scan, windows and dark gaps alike.
    auto behind_another = [&](const LidarWindowDetection& far) {
      for (const LidarWindowDetection& near : *dets)
        if (SeenThrough(far, near, pose)) return true;
      for (const LidarWindowDetection& near : lidar.dark_gaps())
        if (standalone && SeenThrough(far, near, pose)) return true;
      // Right after the flythrough out the open window is too close (or too wide in view)
      // to be detected, and the room's doorway behind it was seen from "outside": an
      // interior doorway made a SAFE estimate. The estimates stand in for the facade.
      if (estimates) {
        for (const EstimateForLinking& e : *estimates) {
          const WindowGeometry& g = e.geometry;
          if (!(std::abs(pose.position.z() - g.center.z()) < 0.5 * g.height + lp.h_tol)) continue;
          LidarWindowDetection near;
          near.e1 = g.LeftEdge2D();
          near.e2 = g.RightEdge2D();
          if (SeenThrough(far, near, pose)) return true;
          // In the window's threshold, flying through it ("inside" flips only at its
          // middle plane), the scans see the room behind it: a doorway 3 m in, seen from
          // within the wall, was an estimate "seen from outside" (generated interior 35).
          if (SeenFromThreshold(far, near, pose, opening.threshold_zone)) return true;
        }
      }
      return false;
    };
    auto drop = [&](std::vector<LidarWindowDetection>* v) {
      const std::size_t before = v->size();
      v->erase(std::remove_if(v->begin(), v->end(), behind_another), v->end());
      *seen_through += before - v->size();
    };
    drop(scratch);
    drop(gaps);
    // A window seen from its own threshold is not seen from outside: just out of the
    // window flown out of (its estimate long lost while exploring), the scans saw a gap
    // of the room's furniture 0.5 m behind its line as a window and counted it "from
    // outside" (generated obstacle_behind 37). It still corrects an estimate.
    for (LidarWindowDetection& d : *scratch)
      if (WithinThreshold(d, pose, opening.threshold_zone)) d.inside = true;
  }
  // From a window's threshold its jambs are seen at grazing incidence, both ways along the
  // facade: a pair from its jamb to the next window's, 2.6 m for a 1.6 m window, linked to
  // its estimate and pulled it 0.55 m aside while the UAV left (generated u_shape 14). In
  // the threshold a pair only corrects an estimate of its width (the window flown through,
  // which the live detections keep aligned in the wind); it starts none.
  if (estimates) {
    auto stray = [&](const LidarWindowDetection& d) {
      if (!WithinThreshold(d, pose, opening.threshold_zone)) return false;
      const Eigen::Vector2d c = 0.5 * (d.e1 + d.e2);
      const double w = (d.e1 - d.e2).norm();
      for (const EstimateForLinking& e : *estimates)
        if ((e.geometry.center.head<2>() - c).norm() < opening.threshold_zone &&
            std::abs(e.geometry.width - w) < 2.0 * lp.w_tol)
          return false;
      return true;
    };
    scratch->erase(std::remove_if(scratch->begin(), scratch->end(), stray), scratch->end());
  }
  dets->swap(*scratch);
}

EnginePipeline::EnginePipeline(EstimationMode mode, std::vector<AprioriWindow> apriori,
                               const EnginePipelineParams& params)
    : lidar_(params.lidar),
      depth_(params.depth),
      estimator_(mode, params.estimator, std::move(apriori)),
      dark_gaps_(params.dark_gaps),
      facade_(params.lidar.facade),
      altitude_(params.altitude),
      opening_(params.opening) {
  lidar_dets_.reserve(32);
  depth_dets_.reserve(16);
  linkable_.reserve(static_cast<std::size_t>(std::max(1, params.estimator.max_estimates)));
  checked_.reserve(64);
  gaps_.reserve(64);
}

void EnginePipeline::OnScan(const LaserScan& scan, const Pose& pose, bool inside,
                            std::optional<double> building_direction, bool sees_black) {
  lidar_dets_.clear();
  dark_gaps_.NextScan();
  if (!inside && !sees_black) facade_.NextScan();
  if (!lidar_.ProcessScan(scan)) return;
  // The facade as the outdoor mode sees it (the indoor mode is blind to it in the sun).
  if (!inside && !sees_black) facade_.AddScan(lidar_.scan(), lidar_.segments(), pose);
  const LidarScanContext ctx =
      FlightScanContext(pose, inside, building_direction, sees_black, &dark_gaps_.verified_open());
  linkable_.clear();
  for (const WindowEstimate& e : estimator_.estimates()) linkable_.push_back({e.id, e.Geometry()});
  // A scan that sees black tells a cover across an estimate from an opening (the
  // command check refuses lines through what it found closed): in every mode, in and out.
  if (sees_black) dark_gaps_.LookAtEstimates(lidar_.scan(), pose, lidar_.params().black_range, linkable_);
  if (UsesApriori(estimator_.mode())) {
    if (!inside && sees_black) dark_gaps_.Look(lidar_.scan(), pose, lidar_.params().black_range);
    lidar_.DetectStandalone(estimator_.apriori(), ctx, &lidar_dets_);
    if (!inside && sees_black) lidar_.DetectInSunlitFacade(estimator_.apriori(), ctx, facade_.lines(), &lidar_dets_);
    FilterDetections(pose, inside, sees_black, true);
    dark_gaps_.AddCandidates(gaps_, &estimator_.apriori());
  } else {
    lidar_.LinkToEstimates(linkable_, ctx, &lidar_dets_);
    FilterDetections(pose, inside, sees_black, false);
  }
  for (const auto& d : lidar_dets_) estimator_.AddLidarDetection(d);
}

void EnginePipeline::FilterDetections(const Pose& pose, bool inside, bool sees_black, bool standalone) {
  FilterFlightDetections(lidar_, pose, inside, sees_black, standalone, dark_gaps_.verified_open(), opening_,
                         &lidar_dets_, &gaps_, &checked_, &opening_stats_, &seen_through_, &linkable_);
}

void EnginePipeline::OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) {
  depth_dets_.clear();
  if (!DetectDepth(image, k, camera, &depth_dets_)) return;
  for (const auto& d : depth_dets_) estimator_.AddDepthDetection(d);
}

bool EnginePipeline::DetectDepth(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera,
                                 std::vector<DepthWindowDetection>* out) {
  if (estimator_.mode() == EstimationMode::kLidarApriori) return false;
  return depth_.Detect(image, k, camera, out);
}

void EnginePipeline::AddDepthDetections(const std::vector<DepthWindowDetection>& detections) {
  depth_dets_.assign(detections.begin(), detections.end());
  for (const auto& d : depth_dets_) estimator_.AddDepthDetection(d);
}

void EnginePipeline::Tick(double t, const Eigen::Vector3d& uav) {
  if (t + 1e-9 < next_step_) return;
  next_step_ = std::max(next_step_ + 1.0 / estimator_.params().rate_hz, t);
  estimator_.Step(uav, t);
}

}  // namespace uavm
