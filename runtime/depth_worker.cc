// depth_worker.cc — See depth_worker.h.
#include "runtime/depth_worker.h"

namespace uavm::runtime {

DepthWorker::DepthWorker(EnginePipeline* pipeline) : pipeline_(pipeline) {
  detections_.reserve(16);
  thread_ = std::thread([this] { Run(); });
}

DepthWorker::~DepthWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void DepthWorker::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return job_ || stop_; });
    if (stop_) return;
    lock.unlock();
    detections_.clear();
    detected_ = pipeline_->DetectDepth(image_, k_, camera_, &detections_);
    lock.lock();
    job_ = false;
    finished_ = true;
    done_.notify_one();
  }
}

void DepthWorker::Collect() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return finished_; });
    finished_ = false;
  }
  pending_ = false;
  pipeline_->AddDepthDetections(detected_ ? detections_ : std::vector<DepthWindowDetection>{});
}

void DepthWorker::Submit(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera,
                         long tick) {
  if (pending_) Collect();
  image_.width = image.width;
  image_.height = image.height;
  image_.depth.assign(image.depth.begin(), image.depth.end());
  k_ = k;
  camera_ = camera;
  job_tick_ = tick;
  pending_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = true;
  }
  wake_.notify_one();
}

void DepthWorker::CollectBefore(long tick) {
  if (pending_ && job_tick_ < tick) Collect();
}

void DepthWorker::CollectAll() {
  if (pending_) Collect();
}

}  // namespace uavm::runtime
