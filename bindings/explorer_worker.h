// explorer_worker.h — The frontier explorer's mapping and plans off the tick's critical path.
//
// Mapping a scan into the occupancy grid takes ~0.8 ms (13 scans a second) and a frontier
// plan ~2–3 ms (once a second); inside the mission's Lua tick they were the engine tick's
// whole tail (p99.9 2.3 ms of the 20 ms tick in every mode). An ExplorerWorker owns a
// FrontierExplorer and runs the jobs handed to it — map this scan at this pose, plan from
// here, plan a path to there — on a thread of its own, one after another in the order they
// were submitted, while the tick goes on and the driver does the rest of its 20 ms.
//
// Deterministic, as the depth detector's worker (runtime/depth_worker.h): nothing is ever
// skipped, raced or dropped. Each job is the very call the synchronous explorer would make,
// made in the same order on the same explorer; whoever reads the explorer (a plan's result,
// the map, the statistics) or changes it otherwise (give_up, block, reset) first waits for
// every submitted job to end (Wait). So every result depends on the sequence of calls
// alone, never on how fast the worker ran: a mission flies identically run to run, loaded
// machine or not, threaded or synchronous. Only the time the tick spends waiting varies.
//
// Bounded: at most kQueueDepth jobs are outstanding; submitting one more waits for the
// oldest. Each slot keeps its scan buffer, so mapping allocates nothing once a slot has
// held a scan of that size.
//
// Thread contract: between Submit and Wait the worker alone touches the explorer and the
// plan result; explorer() and plan() may be used only after Wait (they wait themselves).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>

#include "engine/planning/frontier_exploration.h"

namespace uavm::lua {

class ExplorerWorker {
 public:
  static constexpr int kQueueDepth = 4;

  ExplorerWorker(const OccupancyGridParams& grid, const FrontierParams& frontier);
  // Drops the jobs not yet begun, waits for the one under way, joins the thread.
  ~ExplorerWorker();
  ExplorerWorker(const ExplorerWorker&) = delete;
  ExplorerWorker& operator=(const ExplorerWorker&) = delete;

  // Queue FrontierExplorer::Update(scan, pose) (the scan is copied).
  void SubmitUpdate(const PreparedScan& scan, const Pose& pose);
  // Queue FrontierExplorer::Plan(uav); its result is plan() once waited for.
  void SubmitPlan(const Eigen::Vector2d& uav);
  // Queue FrontierExplorer::PlanTo(uav, target, radius); its result is plan() likewise.
  void SubmitPlanTo(const Eigen::Vector2d& uav, const Eigen::Vector2d& target, double radius);

  // Waits for every submitted job to end.
  void Wait();
  // The explorer (waits first).
  FrontierExplorer& explorer();
  // The result of the last plan job (waits first).
  const ExplorationPlan& plan();

  // CPU time [s] the worker spent on the jobs waited for since the last call (by Wait or
  // by a Submit that found the queue full): the engine work a call made the tick wait
  // for, to be charged to the script's budget as its synchronous form is.
  double TakeWaitedCpu();
  // A job's failure (out of memory), once: empty when none.
  std::string TakeError();
  // Bytes held outside the explorer's fixed grid: the slots' scan buffers.
  std::size_t BufferBytes() const;
  // Upper bound of BufferBytes for scans of at most `beams` beams.
  static std::size_t MaxBufferBytes(int beams);

  // Process-wide, for the benchmarks only (never for missions: their results must not
  // depend on timing): how often a wait found a job still under way, and for how long
  // [s] the waiting thread was blocked in all.
  struct Blocked {
    long waits = 0;
    double seconds = 0.0;
  };
  static Blocked TotalBlocked();

 private:
  enum class Kind { kUpdate, kPlan, kPlanTo };
  struct Job {
    Kind kind = Kind::kUpdate;
    PreparedScan scan;
    Pose pose;
    Eigen::Vector2d uav = Eigen::Vector2d::Zero(), target = Eigen::Vector2d::Zero();
    double radius = 0.0;
    double cpu_s = 0.0;  // the worker's CPU time on it
  };

  Job& NextSlot();   // the slot the next job goes in (waits for the oldest when full)
  void Publish();    // the slot filled: hand it to the worker
  void WaitFor(long count);  // until `count` jobs have ended; their CPU time is charged
  void Run();
  void Execute(Job& job);

  FrontierExplorer explorer_;
  ExplorationPlan plan_;
  Job jobs_[kQueueDepth];
  long submitted_ = 0;  // jobs handed over (tick thread)
  long collected_ = 0;  // jobs whose end the tick thread has seen (tick thread)
  double waited_cpu_s_ = 0.0;

  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  long published_ = 0;  // guarded: jobs the worker may run
  long finished_ = 0;   // guarded: jobs ended
  bool stop_ = false;   // guarded
  std::string error_;   // guarded
  std::thread thread_;
};

}  // namespace uavm::lua
