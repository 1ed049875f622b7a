// explorer_worker.cc — See explorer_worker.h.
#include "bindings/explorer_worker.h"

#include <time.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <new>

namespace uavm::lua {

namespace {
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::atomic<long> blocked_waits{0};
std::atomic<long long> blocked_ns{0};

std::size_t ScanBytes(const PreparedScan& s) {
  return s.ranges.capacity() * sizeof(double) + s.points.capacity() * sizeof(Eigen::Vector2d);
}
}  // namespace

ExplorerWorker::ExplorerWorker(const OccupancyGridParams& grid, const FrontierParams& frontier)
    : explorer_(grid, frontier) {
  thread_ = std::thread([this] { Run(); });
}

ExplorerWorker::~ExplorerWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

ExplorerWorker::Job& ExplorerWorker::NextSlot() {
  if (submitted_ - collected_ >= kQueueDepth) WaitFor(collected_ + 1);
  return jobs_[submitted_ % kQueueDepth];
}

void ExplorerWorker::Publish() {
  ++submitted_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    published_ = submitted_;
  }
  wake_.notify_one();
}

void ExplorerWorker::SubmitUpdate(const PreparedScan& scan, const Pose& pose) {
  Job& job = NextSlot();
  job.kind = Kind::kUpdate;
  // Element-wise copies into the slot's own storage: no allocation once it is big enough.
  job.scan.angle_min = scan.angle_min;
  job.scan.angle_increment = scan.angle_increment;
  job.scan.circular = scan.circular;
  job.scan.ranges.assign(scan.ranges.begin(), scan.ranges.end());
  job.scan.points.assign(scan.points.begin(), scan.points.end());
  job.pose = pose;
  Publish();
}

void ExplorerWorker::SubmitPlan(const Eigen::Vector2d& uav) {
  Job& job = NextSlot();
  job.kind = Kind::kPlan;
  job.uav = uav;
  Publish();
}

void ExplorerWorker::SubmitPlanTo(const Eigen::Vector2d& uav, const Eigen::Vector2d& target, double radius) {
  Job& job = NextSlot();
  job.kind = Kind::kPlanTo;
  job.uav = uav;
  job.target = target;
  job.radius = radius;
  Publish();
}

void ExplorerWorker::WaitFor(long count) {
  if (collected_ >= count) return;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (finished_ < count) {
      const auto t0 = std::chrono::steady_clock::now();
      done_.wait(lock, [&] { return finished_ >= count; });
      blocked_waits.fetch_add(1, std::memory_order_relaxed);
      blocked_ns.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count(),
                           std::memory_order_relaxed);
    }
  }
  for (; collected_ < count; ++collected_) waited_cpu_s_ += jobs_[collected_ % kQueueDepth].cpu_s;
}

void ExplorerWorker::Wait() { WaitFor(submitted_); }

FrontierExplorer& ExplorerWorker::explorer() {
  Wait();
  return explorer_;
}

const ExplorationPlan& ExplorerWorker::plan() {
  Wait();
  return plan_;
}

double ExplorerWorker::TakeWaitedCpu() {
  const double s = waited_cpu_s_;
  waited_cpu_s_ = 0.0;
  return s;
}

std::string ExplorerWorker::TakeError() {
  Wait();
  std::lock_guard<std::mutex> lock(mutex_);
  std::string e;
  e.swap(error_);
  return e;
}

std::size_t ExplorerWorker::BufferBytes() const {
  std::size_t bytes = 0;
  for (const Job& j : jobs_) bytes += ScanBytes(j.scan);
  return bytes;
}

std::size_t ExplorerWorker::MaxBufferBytes(int beams) {
  return static_cast<std::size_t>(kQueueDepth) * static_cast<std::size_t>(beams) *
         (sizeof(double) + sizeof(Eigen::Vector2d));
}

ExplorerWorker::Blocked ExplorerWorker::TotalBlocked() {
  return {blocked_waits.load(std::memory_order_relaxed), 1e-9 * static_cast<double>(blocked_ns.load(std::memory_order_relaxed))};
}

void ExplorerWorker::Execute(Job& job) {
  switch (job.kind) {
    case Kind::kUpdate: explorer_.Update(job.scan, job.pose); break;
    case Kind::kPlan: plan_ = explorer_.Plan(job.uav); break;
    case Kind::kPlanTo: plan_ = explorer_.PlanTo(job.uav, job.target, job.radius); break;
  }
}

void ExplorerWorker::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return published_ > finished_ || stop_; });
    if (stop_) return;
    Job& job = jobs_[finished_ % kQueueDepth];
    lock.unlock();
    const double t0 = ThreadCpuSeconds();
    std::string failure;
    try {
      Execute(job);
    } catch (const std::bad_alloc&) {
      failure = "out of memory in the explorer's worker";
    } catch (const std::exception& e) {
      failure = e.what();
    }
    job.cpu_s = ThreadCpuSeconds() - t0;
    lock.lock();
    if (!failure.empty() && error_.empty()) error_ = failure;
    ++finished_;
    done_.notify_one();
  }
}

}  // namespace uavm::lua
