// depth_detector_fuzz.cc — libFuzzer: depth images into the depth detector and the
// estimator, through EnginePipeline::DetectDepth and AddDepthDetections (OnDepthFrame's
// halves). Size (up to 160 x 120: the working resolution;
// sometimes a depth vector of the wrong length), intrinsics (sometimes zero, negative or
// not finite) and the camera pose (sometimes not finite) come from the input; the pixels
// are a wall (depth and tilt from the input) with up to four rectangles cut in or stuck
// on, then single pixels overwritten with anything (0, NaN, inf, negative, any float), so
// that holes, frames and noise are all cheap to reach. Invariants: a refused frame gives
// no detections; at most max_detections, every one finite with positive sizes.
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/engine_pipeline.h"
#include "engine/perception/depth_window_detector.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

using uavm::fuzz::Check;
using uavm::fuzz::Finite;
using uavm::fuzz::Number;

uavm::DepthImage ReadImage(FuzzedDataProvider& in) {
  uavm::DepthImage image;
  image.width = in.ConsumeIntegralInRange<int>(-1, 160);
  image.height = in.ConsumeIntegralInRange<int>(-1, 120);
  const int w = std::max(image.width, 0), h = std::max(image.height, 0);
  std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (in.ConsumeIntegral<std::uint8_t>() == 0) n = in.ConsumeIntegralInRange<std::size_t>(0, 160 * 120);
  image.depth.assign(n, 0.0f);
  // The wall: depth + gradients in x and y.
  const float d0 = static_cast<float>(Finite(in, 0.0, 12.0));
  const float gx = static_cast<float>(Finite(in, -0.05, 0.05));
  const float gy = static_cast<float>(Finite(in, -0.05, 0.05));
  for (std::size_t i = 0; i < n; ++i) {
    const int x = w > 0 ? static_cast<int>(i % static_cast<std::size_t>(w)) : 0;
    const int y = w > 0 ? static_cast<int>(i / static_cast<std::size_t>(w)) : 0;
    image.depth[i] = d0 + gx * static_cast<float>(x) + gy * static_cast<float>(y);
  }
  // Rectangles: holes (deeper, or no data) and protrusions.
  const int rects = in.ConsumeIntegralInRange<int>(0, 4);
  for (int r = 0; r < rects && w > 0 && h > 0; ++r) {
    const int x0 = in.ConsumeIntegralInRange<int>(0, w - 1), y0 = in.ConsumeIntegralInRange<int>(0, h - 1);
    const int x1 = in.ConsumeIntegralInRange<int>(x0, w - 1), y1 = in.ConsumeIntegralInRange<int>(y0, h - 1);
    const float d = static_cast<float>(Number(in, 0.0, 15.0));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
        if (i < n) image.depth[i] = d;
      }
  }
  // Single pixels, anything.
  while (n > 0 && in.remaining_bytes() > 24 && in.ConsumeBool()) {
    const std::size_t i = in.ConsumeIntegralInRange<std::size_t>(0, n - 1);
    image.depth[i] = static_cast<float>(Number(in, -1.0, 20.0));
  }
  return image;
}

void CheckDetections(const std::vector<uavm::DepthWindowDetection>& dets, int max) {
  Check(static_cast<int>(dets.size()) <= max);
  for (const auto& d : dets) {
    Check(d.center.allFinite() && d.normal.allFinite() && std::isfinite(d.distance));
    Check(std::isfinite(d.width) && std::isfinite(d.height) && d.width > 0 && d.height > 0);
    for (const Eigen::Vector3d& c : d.corners) Check(c.allFinite());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavm;
  FuzzedDataProvider in(data, size);
  DepthDetectorParams params;
  if (in.ConsumeBool()) params.apriori_sizes.push_back({Finite(in, 0.1, 5), Finite(in, 0.1, 5)});
  // The working resolution the engine runs at (160), or a coarser one so that a 160 px
  // image is block-downsampled.
  if (in.ConsumeBool()) params.working_width = in.ConsumeBool() ? 80 : 40;
  DepthImage image = ReadImage(in);
  CameraIntrinsics k = CameraIntrinsics::FromFov(std::max(image.width, 1), std::max(image.height, 1),
                                                 Finite(in, 0.3, 2.5));
  if (in.ConsumeBool()) {
    k.fx = Number(in, -10, 2000);
    k.fy = Number(in, -10, 2000);
    k.cx = Number(in, -100, 400);
    k.cy = Number(in, -100, 300);
  }
  Pose uav;
  uav.position = {Finite(in, -50, 50), Finite(in, -50, 50), Finite(in, -5, 20)};
  uav.roll = Finite(in, -0.5, 0.5);
  uav.pitch = Finite(in, -0.5, 0.5);
  uav.yaw = Finite(in, -7, 7);
  CameraPose camera = CameraPose::FromUav(uav);
  if (in.ConsumeIntegral<std::uint8_t>() == 0) camera.position.x() = Number(in, -1, 1);

  // The detector runs once, inside the pipeline, in the two halves OnDepthFrame is made of
  // (the runtime's depth worker calls them apart): running a DepthWindowDetector of the
  // same parameters on the same frame beside it, as this target first did, computed the
  // same detections twice and halved the executions per second.
  EnginePipelineParams pp;
  pp.depth = params;
  EnginePipeline pipeline(EstimationMode::kRealsenseLidar, {}, pp);
  std::vector<DepthWindowDetection> out;
  if (pipeline.DetectDepth(image, k, camera, &out)) {
    CheckDetections(out, params.max_detections);
    pipeline.AddDepthDetections(out);
  } else {
    Check(out.empty());
  }
  CheckDetections(pipeline.last_depth_detections(), params.max_detections);
  pipeline.Tick(0.1, uav.position);
  for (const WindowEstimate& e : pipeline.estimator().estimates()) Check(e.x.allFinite());
  return 0;
}
