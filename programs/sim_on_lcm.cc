// sim_on_lcm.cc — The simulator publishing to, and flown over, LCM (see sim_on_lcm.h).
#include "programs/sim_on_lcm.h"

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "drivers/lcm/lcm_driver.h"
#include "drivers/sim/passages.h"
#include "drivers/sim/world_loader.h"
#include "programs/engine_config_apply.h"
#include "programs/explored_area.h"
#include "programs/lcm_programs.h"
#include "runtime/engine_loop.h"
#include "runtime/engine_runner.h"
#include "programs/progress_line.h"
#include "programs/truth_scorer.h"
#include "runtime/tick_clock.h"
#include "uavm_lcm/altitude_t.hpp"
#include "uavm_lcm/depth_image_t.hpp"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/mission_status_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"
#include "uavm_lcm/sensor_modes_t.hpp"
#include "uavm_lcm/trajectory_reference_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace uavm::programs {

using namespace lcmio;
using runtime::TickClock;

namespace {

template <typename Msg>
std::vector<std::uint8_t> Encode(const Msg& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

// What comes back over LCM for the simulated UAV: references, sensor modes, the status.
// Untyped subscriptions, decoded here: a message that does not decode is ignored.
struct Inbox {
  std::unique_ptr<uavm_lcm::trajectory_reference_t> reference;
  std::unique_ptr<uavm_lcm::window_estimates_t> estimates;  // the external engine's
  std::unique_ptr<uavm_lcm::mission_status_t> status;        // the external engine's latest
  std::unique_ptr<uavm_lcm::sensor_modes_t> modes;
  std::unique_ptr<uavm_lcm::altitude_t> altitude;
  bool finished = false, success = false;
  std::string message;
  template <typename Msg>
  static std::unique_ptr<Msg> Decode(const lcm::ReceiveBuffer* rbuf) {
    auto m = std::make_unique<Msg>();
    // Whatever a corrupt message makes lcm-gen's decoder throw is a message dropped.
    if (!lcmio::DecodeAny(m.get(), rbuf->data, static_cast<int>(rbuf->data_size))) return nullptr;
    return m;
  }
  void OnReference(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (auto m = Decode<uavm_lcm::trajectory_reference_t>(rbuf)) reference = std::move(m);
  }
  void OnModes(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (auto m = Decode<uavm_lcm::sensor_modes_t>(rbuf)) modes = std::move(m);
  }
  void OnAltitude(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (auto m = Decode<uavm_lcm::altitude_t>(rbuf)) altitude = std::move(m);
  }
  void OnEstimates(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (auto m = Decode<uavm_lcm::window_estimates_t>(rbuf)) estimates = std::move(m);
  }
  void OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    auto m = Decode<uavm_lcm::mission_status_t>(rbuf);
    if (!m) return;
    if (m->finished && !finished) finished = true, success = m->success, message = m->message;
    status = std::move(m);
  }
};

}  // namespace

int RunSimOnLcm(const SimLcmOptions& o, Json* json, std::string* error) {
  sim::World world;
  try {
    world = sim::LoadWorldFile(o.sim.world);
  } catch (const sim::WorldError& e) {
    *error = e.what();
    return 2;
  }
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    *error = "cannot open LCM at '" + o.url + "'";
    return 2;
  }
  sim::SimConfig cfg;
  cfg.depth_enabled = o.sim.mode != EstimationMode::kLidarApriori;
  cfg.depth.width = o.sim.depth_w;
  cfg.depth.height = o.sim.depth_h;
  sim::Simulator s(world, cfg, o.sim.seed);
  sim::PassageCounter passages(s);

  Inbox inbox;
  // The engine in this process: the LCM driver fed the messages as they are published.
  struct Engine {
    Engine(const runtime::EngineLoopConfig& c, const runtime::EngineRunnerConfig& rc, lcm::LCM* out)
        : driver(LcmDriverConfig{}, out), loop(c), runner(&loop, &driver, rc) {}
    LcmDriver driver;
    runtime::EngineLoop loop;
    runtime::EngineRunner runner;
  };
  std::unique_ptr<Engine> engine;
  lcm.subscribe(kAltitude, &Inbox::OnAltitude, &inbox);
  if (o.external) {
    lcm.subscribe(kTrajectory, &Inbox::OnReference, &inbox);
    lcm.subscribe(kSensorModes, &Inbox::OnModes, &inbox);
    lcm.subscribe(kMissionStatus, &Inbox::OnStatus, &inbox);
    lcm.subscribe(kWindowEstimates, &Inbox::OnEstimates, &inbox);
  } else {
    runtime::EngineLoopConfig ec;
    ApplyEngineConfig(o.sim.engine, &ec);  // --config
    ec.mode = o.sim.mode;
    if (ec.apriori.empty()) ec.apriori = world.apriori;
    ec.limits.fence_min = world.bounds_min;
    ec.limits.fence_max = world.bounds_max;
    ec.bumper_enabled = o.sim.bumper;
    ec.mission = o.sim.mission;
    ec.library_dirs = o.sim.library_dirs;
    ec.params = o.sim.params;
    ec.sandbox.call_budget_s = o.sim.lua_budget;
    ec.sandbox.memory_bytes = static_cast<std::size_t>(o.sim.lua_memory_mb * 1024 * 1024);
    runtime::EngineRunnerConfig rc;
    ApplyEngineConfig(o.sim.engine, &rc);
    engine = std::make_unique<Engine>(ec, rc, &lcm);
    ApplyEngineConfig(o.sim.engine, &engine->loop);  // uavm.WallFollower{} defaults
    if (!engine->runner.Start(error)) return 2;
    PublishConfigLog(&lcm, lua::EffectiveConfigLua(EffectiveEngineConfig(o.sim.engine, ec)));
    // The engine's own references reach the simulated tracker directly; they also go out.
    lcm.subscribe(kTrajectory, &Inbox::OnReference, &inbox);
    lcm.subscribe(kSensorModes, &Inbox::OnModes, &inbox);
  }

  // Time stamps: the simulated clock started at the wall clock's time (milliseconds).
  const std::int64_t epoch_us =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count() * 1000;
  auto stamp = [&](double t) { return epoch_us + static_cast<std::int64_t>(std::llround(t * 1e6)); };
  // A full send buffer refuses the message (the socket does not block): try again after a
  // moment rather than lose it, so that a logger beside the simulation gets everything.
  int publish_retries = 0, publish_failures = 0;
  auto send = [&](const char* channel, const std::vector<std::uint8_t>& bytes) {
    int tries = 0;
    while (lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) {
      if (++tries > 200) {
        ++publish_failures;
        break;
      }
      ++publish_retries;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (engine) engine->driver.Push(channel, bytes.data(), static_cast<int>(bytes.size()));
  };
  std::int32_t scan_seq = 0, image_seq = 0, range_seq = 0, odom_seq = 0;
  std::optional<TickClock> clock;
  if (o.speed > 0) clock.emplace(0.02, o.speed);
  const auto wall0 = std::chrono::steady_clock::now();
  const int steps = std::max(1, static_cast<int>(std::lround(0.02 / cfg.physics_dt)));
  bool finished = false, success = false;
  std::string message = "time limit reached";
  TruthScorer truth;
  // The rooms' explored area, from the scans as published (the in-process engine's
  // bumper radius as the body's clearance, else the default one).
  ExploredAreaOptions explored_options;
  if (engine) explored_options.clearance = engine->loop.config().bumper.radius;
  explored_options.body_half_height = cfg.body_half.z();
  ExploredArea explored(s.scene(), explored_options);
  PreparedScan explored_scan;
  BeamDefects explored_defects;
  std::vector<WindowEstimate> external_estimates;  // the external engine's, as last published
  int external_errors = 0;
  std::int64_t ticks_seen = 0;
  ProgressLine progress(!o.quiet);
  while (s.time() < o.sim.time_limit && !finished && !(o.interrupted && *o.interrupted)) {
    for (int i = 0; i < steps; ++i) {
      s.Step();
      passages.Update(s);
      if (auto scan = s.TakeScan()) {
        ApplyRplidarArrayConvention(scan->scan);
        if (PrepareScan(scan->scan, ScanLimits{}, &explored_scan, &explored_defects) == ScanRejection::kNone)
          explored.OnScan(explored_scan, scan->truth);
        uavm_lcm::laser_scan_t m{};
        m.utime = stamp(scan->stamp);
        m.seq = ++scan_seq;
        m.mode = scan->mode == sim::LidarMode::kSensitivity ? 1 : 0;
        m.angle_min = scan->scan.angle_min;
        m.angle_increment = scan->scan.angle_increment;
        m.range_min = scan->scan.range_min;
        m.range_max = scan->scan.range_max;
        m.ranges.assign(scan->scan.ranges.begin(), scan->scan.ranges.end());
        m.nranges = static_cast<int>(m.ranges.size());
        send(kLaserScan, Encode(m));
      }
      if (auto f = s.TakeDepthFrame()) {
        uavm_lcm::depth_image_t m{};
        m.utime = stamp(f->stamp);
        m.seq = ++image_seq;
        m.width = static_cast<int16_t>(f->image.width);
        m.height = static_cast<int16_t>(f->image.height);
        m.fx = f->intrinsics.fx, m.fy = f->intrinsics.fy, m.cx = f->intrinsics.cx, m.cy = f->intrinsics.cy;
        for (int k = 0; k < 3; ++k) m.camera_offset[k] = cfg.depth.offset[k];
        m.depth = f->image.depth;
        m.ndepth = static_cast<int>(m.depth.size());
        send(kDepthImage, Encode(m));
      }
      if (auto r = s.TakeRangefinders()) {
        uavm_lcm::rangefinders_t m{};
        m.utime = stamp(r->stamp);
        m.seq = ++range_seq;
        m.lower = r->lower;
        m.upper = r->upper;
        send(kRangefinders, Encode(m));
      }
    }
    uavm_lcm::odometry_t od{};
    od.utime = stamp(s.time());
    od.seq = ++odom_seq;
    od.source = s.TrulyInside() ? 1 : 0;
    const Pose p = s.EstimatedPose();
    for (int k = 0; k < 3; ++k) od.pose.position[k] = p.position[k], od.velocity[k] = s.EstimatedVelocity()[k];
    od.pose.roll = p.roll, od.pose.pitch = p.pitch, od.pose.yaw = p.yaw;
    send(kOdometry, Encode(od));
    if (engine) {
      engine->runner.Drain();
      if (!engine->runner.summary().start_error.empty()) {
        *error = engine->runner.summary().start_error;
        return 2;
      }
      // Scored as SimMission scores (once per engine tick: the last command of the drain).
      if (engine->runner.summary().ticks > ticks_seen) {
        ticks_seen = engine->runner.summary().ticks;
        const MissionCommand& cmd = *engine->runner.last_output().command;
        truth.OnTick(s, engine->loop.pipeline().estimator().estimates(), cmd.used_window,
                     cmd.kind == MissionCommand::Kind::kHover, engine->loop.host().errors());
      }
    }
    // What came back: the engine's (same process: delivered by handle) or another's.
    while (lcm.handleTimeout(0) > 0) {
    }
    if (inbox.modes) {
      s.SetLidarMode(inbox.modes->lidar_mode == 1 ? sim::LidarMode::kSensitivity : sim::LidarMode::kStability);
      inbox.modes.reset();
    }
    if (inbox.altitude) {
      if (std::isfinite(inbox.altitude->altitude)) s.SetAltitudeEstimate(inbox.altitude->altitude);
      inbox.altitude.reset();
    }
    if (!engine) {
      // The external engine's estimates and status, as published: no used window on LCM.
      if (inbox.estimates) {
        external_estimates.clear();
        for (const auto& m : inbox.estimates->estimates) {
          WindowEstimate e;
          e.id = m.id;
          for (int k = 0; k < 6; ++k) e.x[k] = m.x[k];
          e.safe = m.safe;
          e.detections = m.detections;
          e.last_correction_time = m.updated;
          // Not on the wire: which detections were depth ones. In the depth modes the
          // altitude may come from them (TruthScorer::FrameError).
          e.depth_detections = o.sim.mode == EstimationMode::kLidarApriori ? 0 : m.detections;
          external_estimates.push_back(e);
        }
        inbox.estimates.reset();
      }
      if (inbox.status) external_errors = inbox.status->mission_errors;
      truth.OnTick(s, external_estimates, -1, inbox.reference && inbox.reference->points.size() == 1, external_errors);
    }
    if (inbox.reference) {
      TrajectoryReference ref;
      ref.dt = inbox.reference->dt;
      for (const auto& q : inbox.reference->points) ref.Push({q.x, q.y, q.z, q.heading});
      // One point is a goal to hold (the engine's hover is one at the UAV's position).
      if (ref.size >= 1) s.SetReference(ref);
      inbox.reference.reset();
    }
    if (engine && engine->runner.summary().finished) {
      finished = true;
      success = engine->runner.summary().success;
      message = engine->runner.summary().message;
    } else if (inbox.finished) {
      finished = true;
      success = inbox.success;
      message = inbox.message;
    }
    progress.Update(engine ? engine->loop.host().StateName() : (inbox.status ? inbox.status->state : std::string()),
                    s.time());
    if (clock) clock->WaitNext();
  }
  progress.Clear();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!finished && o.interrupted && *o.interrupted) message = "interrupted";
  // The summary of `uavm sim`, computed the same way (TruthScorer, the passage counter).
  SimSummary r;
  r.collisions = static_cast<int>(s.collisions().size());
  r.finished = finished;
  r.success = finished && success && r.collisions == 0;
  r.message = message;
  r.windows_entered = passages.count();
  r.passages = passages.log();
  r.min_clearance_m = s.min_clearance();
  r.sim_time_s = s.time();
  r.wall_time_s = wall;
  r.real_time_factor = wall > 0 ? s.time() / wall : 0.0;
  r.windows = truth.WindowScores(s);
  r.safe_estimates = truth.SafeEstimates();
  r.false_safe_estimates = truth.FalseSafeCount();
  r.after_first_error = truth.after_first_error();
  r.explored = explored.Summary();
  r.world = world.name;
  r.mission = o.external ? "" : o.sim.mission;
  r.mode = ToString(o.sim.mode);
  r.seed = o.sim.seed;
  if (engine) {
    r.mission_errors = engine->loop.host().errors();
    r.commands_refused = engine->loop.stats().commands_refused;
    r.trajectories_cut = engine->loop.stats().trajectories_cut;
  } else if (inbox.status) {
    r.mission_errors = inbox.status->mission_errors;
    r.commands_refused = inbox.status->commands_refused;
    r.trajectories_cut = inbox.status->trajectories_cut;
  }
  *json = r.ToJson();
  if (!engine) {
    // What another process knows: which estimate its mission flew through is not on LCM,
    // nor (before its first status) its counts.
    (*json)["window_errors"] = nullptr;
    (*json)["mission"] = inbox.status ? Json(inbox.status->mission) : Json(nullptr);
    if (!inbox.status)
      for (const char* k : {"mission_errors", "commands_refused", "trajectories_cut"}) (*json)[k] = nullptr;
  }
  (*json)["lcm"] = {{"url", o.url},
                    {"engine", o.external ? "external" : "in-process"},
                    {"messages_published", scan_seq + image_seq + range_seq + odom_seq},
                    {"publish_retries", publish_retries},
                    {"publish_failures", publish_failures}};
  if (!o.quiet)
    std::printf("uavm sim (LCM %s): %s after %.1f s (%.1fx real time); %d collisions, %d windows entered\n", o.url.c_str(),
                message.c_str(), s.time(), r.real_time_factor, r.collisions, r.windows_entered);
  return r.success ? 0 : 1;
}

}  // namespace uavm::programs
