// depth_worker.h — The depth window detector off the tick's critical path.
//
// The depth detector takes 0.2–0.4 ms a frame (15 frames a second), which made the
// engine tick's p99.9 exceed 0.6 ms in the depth modes while every other tick takes
// ~10 µs. A frame handed in during tick k is examined on this worker's thread while the
// driver does the rest of its 20 ms (physics, rendering, I/O); its detections are
// collected at tick k + 1, before the estimator's step. Collection always waits for the
// job — the detector is never skipped or raced — so the results, and every mission, stay
// deterministic: the estimator sees each frame's detections one tick later, at the same
// place in the tick, on every run.
//
// Thread contract: between Submit and Collect the worker alone touches the pipeline's
// depth detector (EnginePipeline::DetectDepth); the tick thread touches everything else.
// The frame is copied into a buffer of the worker's own (no allocation once it has held a
// frame of that size).
#pragma once

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/engine_pipeline.h"

namespace uavm::runtime {

class DepthWorker {
 public:
  explicit DepthWorker(EnginePipeline* pipeline);
  ~DepthWorker();
  DepthWorker(const DepthWorker&) = delete;
  DepthWorker& operator=(const DepthWorker&) = delete;

  // Starts examining a frame. A job still pending is collected (and fed) first.
  void Submit(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera, long tick);
  // Feeds the estimator with the detections of a job submitted before `tick` (waiting for
  // it to end); does nothing when no such job is pending.
  void CollectBefore(long tick);
  // Waits for any pending job and feeds it (at a reload, at the end).
  void CollectAll();

 private:
  void Run();
  void Collect();

  EnginePipeline* pipeline_;
  DepthImage image_;
  CameraIntrinsics k_;
  CameraPose camera_;
  std::vector<DepthWindowDetection> detections_;
  bool detected_ = false;
  long job_tick_ = -1;
  bool pending_ = false;  // submitted and not yet collected (tick thread only)

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool job_ = false;       // a job for the worker (guarded)
  bool finished_ = false;  // the job is done (guarded)
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace uavm::runtime
