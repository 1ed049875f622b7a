// lidar_detector_fuzz.cc — libFuzzer: bytes as a LaserScan (angle_min, increment, range
// limits, ranges with NaN / inf / negative beams) into the LiDAR window detector — edge
// candidates (Alg. 1 + 2), Alg. 3 against a few existing estimates, Alg. 4 against a-priori
// windows, inside and outside, with and without a building direction — and then the same
// scans through EnginePipeline::OnScan and its estimator ticks. The pose, estimates and
// a-priori windows are finite and bounded (the engine validates them before they get
// here); the scan is anything a driver could hand in. Invariants: a refused scan leaves no
// candidates; every detection is finite; the estimates the pipeline keeps are finite; the
// openings its scans that see black found closed are finite rectangles, and the command
// check takes a line through each.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/command/command_check.h"
#include "engine/engine_pipeline.h"
#include "engine/perception/lidar_window_detector.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

using uavm::fuzz::Check;
using uavm::fuzz::Finite;
using uavm::fuzz::Number;

uavm::LaserScan ReadScan(FuzzedDataProvider& in) {
  uavm::LaserScan scan;
  // Most scans have at most as many beams as the input has bytes left for (two a beam, up
  // to 2000); one in eight asks for up to 17 000 (past ScanLimits::max_beams, 16 384) and
  // gets the beams the bytes do not fill as 0 m (no return). Long and refused scans stay
  // reachable without every other input paying for thousands of beams of zeros (half of
  // the inputs did: 54 executions/s).
  const bool long_scan = (in.ConsumeIntegral<std::uint8_t>() & 7u) == 0;
  const int filled = static_cast<int>(std::min<std::size_t>(in.remaining_bytes() / 2, 2000));
  const int beams = in.ConsumeIntegralInRange<int>(0, long_scan ? 17000 : filled);
  scan.angle_min = Number(in, -7.0, 7.0);
  scan.angle_increment = Number(in, -0.01, 0.05);
  if (in.ConsumeBool()) {
    scan.range_min = Number(in, -1.0, 1.0);
    scan.range_max = Number(in, -1.0, 40.0);
  }
  scan.ranges.resize(static_cast<std::size_t>(beams));
  // Ranges as millimetres from two bytes (walls, jumps and gaps are cheap to reach), with
  // the top values as the defects a broken driver sends.
  for (double& r : scan.ranges) {
    const auto v = in.ConsumeIntegral<std::uint16_t>();
    if (v >= 0xfffc) {
      const double special[] = {std::nan(""), INFINITY, -1.0, 0.0};
      r = special[v - 0xfffc];
    } else {
      r = v * 1e-3;
    }
  }
  return scan;
}

uavm::Pose ReadPose(FuzzedDataProvider& in) {
  uavm::Pose p;
  p.position = {Finite(in, -50, 50), Finite(in, -50, 50), Finite(in, -5, 20)};
  p.roll = Finite(in, -0.5, 0.5);
  p.pitch = Finite(in, -0.5, 0.5);
  p.yaw = Finite(in, -7, 7);
  return p;
}

void CheckDetections(const std::vector<uavm::LidarWindowDetection>& dets) {
  for (const auto& d : dets) {
    Check(d.e1.allFinite() && d.e2.allFinite() && std::isfinite(d.z) && std::isfinite(d.scan_z));
    Check(std::isfinite(d.edge_var1) && std::isfinite(d.edge_var2));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavm;
  FuzzedDataProvider in(data, size);
  std::vector<AprioriWindow> apriori(in.ConsumeIntegralInRange<std::size_t>(0, 3));
  for (AprioriWindow& w : apriori) {
    w.width = Finite(in, 0.05, 50);
    w.height = Finite(in, 0.05, 50);
    w.altitude = Finite(in, -5, 20);
  }
  std::vector<EstimateForLinking> estimates(in.ConsumeIntegralInRange<std::size_t>(0, 3));
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    estimates[i].id = static_cast<int>(i);
    estimates[i].geometry.center = {Finite(in, -50, 50), Finite(in, -50, 50), Finite(in, -5, 20)};
    estimates[i].geometry.yaw = Finite(in, -7, 7);
    estimates[i].geometry.width = Finite(in, 0.05, 10);
    estimates[i].geometry.height = Finite(in, 0.05, 10);
  }
  const auto mode = static_cast<EstimationMode>(in.ConsumeIntegralInRange<int>(0, 2));
  EnginePipeline pipeline(mode, apriori);
  LidarWindowDetector detector;
  std::vector<Eigen::Vector3d> verified;
  double t = 0.0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();  // the UAV at the last scan
  for (int round = 0; round < 3 && in.remaining_bytes() > 0; ++round) {
    const Pose pose = ReadPose(in);
    LidarScanContext ctx;
    ctx.uav = pose;
    ctx.inside = in.ConsumeBool();
    if (in.ConsumeBool()) ctx.building_direction = Finite(in, -7, 7);
    ctx.black_invisible = in.ConsumeBool();
    if (in.ConsumeBool()) {
      verified.push_back({Finite(in, -50, 50), Finite(in, -50, 50), Finite(in, -5, 20)});
      ctx.verified_open = &verified;
    }
    const LaserScan scan = ReadScan(in);
    std::vector<LidarWindowDetection> out;
    if (detector.ProcessScan(scan)) {
      detector.LinkToEstimates(estimates, ctx, &out);
      detector.DetectStandalone(apriori, ctx, &out);
      CheckDetections(out);
      CheckDetections(detector.dark_gaps());
    } else {
      Check(detector.candidates().empty());
    }
    pipeline.OnScan(scan, pose, ctx.inside, ctx.building_direction, !ctx.black_invisible);
    CheckDetections(pipeline.last_lidar_detections());
    t += 0.1;
    pipeline.Tick(t, pose.position);
    last = pose.position;
  }
  for (const WindowEstimate& e : pipeline.estimator().estimates()) Check(e.x.allFinite());
  // Openings the scans that see black found closed: finite rectangles, bounded storage;
  // the command check takes them (a line from the last pose through each one's centre).
  const std::vector<ClosedOpening>& closed = pipeline.dark_gaps().closed();
  Check(static_cast<int>(closed.size()) <= DarkGapParams{}.max_closed);  // the pipeline's defaults
  CommandSurroundings around;
  around.closed = &closed;
  for (const ClosedOpening& c : closed) {
    Check(c.e1.allFinite() && c.e2.allFinite() && std::isfinite(c.z_min) && std::isfinite(c.z_max) && c.z_min <= c.z_max);
    const Eigen::Vector2d mid = 0.5 * (c.e1 + c.e2);
    const Eigen::Vector3d from = last, to(mid.x(), mid.y(), 0.5 * (c.z_min + c.z_max));
    TrajectoryReference line;
    line.dt = 0.2;
    line.Push({from.x(), from.y(), from.z(), 0.0});
    line.Push({to.x(), to.y(), to.z(), 0.0});
    line.Push({2 * to.x() - from.x(), 2 * to.y() - from.y(), 2 * to.z() - from.z(), 0.0});
    (void)CheckTrajectory(line, from, CommandLimits{}, around);
  }
  return 0;
}
