// lcm_programs.cc — The engine live on LCM and over a log (see lcm_programs.h).
#include "programs/lcm_programs.h"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <fstream>
#include <sys/stat.h>

#include "programs/engine_config_apply.h"
#include "programs/progress_line.h"
#include "programs/sim_recorder.h"
#include "drivers/report/report_writer.h"
#include "drivers/sim/world_loader.h"
#include "runtime/repl_evaluator.h"
#include "runtime/repl_server.h"
#include "uavm_lcm/log_line_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace uavm::programs {

namespace {

Json FaultsJson(const FaultCounts& f) {
  Json j = Json::object();
  for (int k = 0; k < static_cast<int>(InputFault::kCount); ++k) j[ToString(static_cast<InputFault>(k))] = f.count[k];
  return j;
}

Json EstimatesJson(const WindowEstimator& est) {
  Json a = Json::array();
  for (const WindowEstimate& e : est.estimates())
    a.push_back({{"id", e.id}, {"x", Rounded(e.x[0])}, {"y", Rounded(e.x[1])}, {"z", Rounded(e.x[2])},
                 {"yaw", Rounded(e.x[3])}, {"width", Rounded(e.x[4])}, {"height", Rounded(e.x[5])}, {"safe", e.safe}});
  return a;
}

// The summary (summary_json.h) of the engine on LCM data: no simulator behind it, so no
// truth: collisions, clearance, passages, window errors and SAFE estimates' scores are
// null. The flight's clock is the data's (sensor time stamps): lcm.data_time_s, and the
// real-time factor is data time over wall time. `unfinished`: the message when the
// mission did not finish.
Json SummaryJson(const RunOptions& o, const runtime::EngineRunner& runner, std::int64_t messages, double wall,
                 const std::string& world_name, const std::string& unfinished) {
  const runtime::EngineRunnerSummary& r = runner.summary();
  const WindowEstimator& est = runner.loop().pipeline().estimator();
  Json j = SummarySkeleton();
  j["success"] = r.finished && r.success;
  j["wall_time_s"] = Rounded(wall);
  j["real_time_factor"] = wall > 0 ? Rounded(r.data_seconds / wall) : Json(nullptr);
  j["mode"] = ToString(o.loop.mode);
  j["message"] = r.finished ? r.message : unfinished;
  j["finished"] = r.finished;
  if (!world_name.empty()) j["world"] = world_name;
  j["mission"] = o.loop.mission;
  j["mission_errors"] = runner.loop().host().errors();
  j["commands_refused"] = runner.loop().stats().commands_refused;
  j["trajectories_cut"] = runner.loop().stats().trajectories_cut;
  j["lcm"] = {{"messages", messages},
              {"ticks", r.ticks},
              {"data_time_s", Rounded(r.data_seconds)},
              {"failsafe_ticks", r.failsafe_ticks},
              {"faults", FaultsJson(r.faults)},
              {"best_id", est.best_id()},
              {"estimates", EstimatesJson(est)}};
  return j;
}

// A driver that records what passes through it for a report: what the engine saw and
// did (no truth but the world's map), fed as the flight goes.
class RecordingDriver : public Driver, private SensorSink {
 public:
  RecordingDriver(Driver* inner, runtime::EngineLoop* loop, report::FlightRecorder* recorder)
      : inner_(inner), loop_(loop), recorder_(recorder) {}
  void SetRunner(const runtime::EngineRunner* runner) { runner_ = runner; }

  void Start(SensorSink* sink) override {
    sink_ = sink;
    inner_->Start(this);
  }
  DriverStep Advance(SensorSink* sink) override {
    sink_ = sink;
    return inner_->Advance(this);
  }
  void Send(const EngineOutput& out) override {
    const double t = out.t;
    const MissionCommand& cmd = *out.command;
    recorder_->UsedWindow(cmd.used_window);
    recorder_->OnLidarMode(t, sensitivity_ ? "sensitivity" : "stability");
    for (const EngineOutput::LogLine& l : *out.log)
      recorder_->Event(t, l.level == 0 ? "log" : l.level == 1 ? "warning" : "error", l.text);
    if (runner_) {
      const FaultCounts& f = runner_->summary().faults;
      for (int k = 0; k < static_cast<int>(InputFault::kCount); ++k) {
        if (f.count[k] > faults_recorded_.count[k])
          recorder_->Event(t, "fault", std::string(ToString(static_cast<InputFault>(k))) + ": " +
                                           std::to_string(f.count[k]) + " so far");
      }
      faults_recorded_ = f;
      if (recorder_->SampleDue(t) && runner_->odometry()) {
        const Eigen::Vector3d p = runner_->odometry()->pose.position;  // no truth here: the estimate
        recorder_->OnSample(t, p, p, loop_->host().StateName(), loop_->pipeline().estimator());
      }
    }
    if (cmd.finished) recorder_->Event(t, "finish", (cmd.success ? "success: " : "failure: ") + cmd.message);
    inner_->Send(out);
  }
  void OnAltitude(double t, double altitude) override { inner_->OnAltitude(t, altitude); }

 private:
  void OnOdometry(const Odometry& o) override {
    z_ = o.pose.position.z();
    sink_->OnOdometry(o);
  }
  void OnScan(double t, const LaserScan& scan, const Pose& pose, bool sensitivity) override {
    sink_->OnScan(t, scan, pose, sensitivity);
    recorder_->OnScan(loop_->pipeline().lidar().scan(), pose);
    recorder_->OnLidarDetections(t, loop_->pipeline().last_lidar_detections());
  }
  void OnDepthFrame(double t, const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) override {
    sink_->OnDepthFrame(t, image, k, camera);
    recorder_->OnDepthDetections(t, loop_->pipeline().last_depth_detections());
  }
  void OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections) override {
    sink_->OnDepthDetections(t, detections);
    recorder_->OnDepthDetections(t, detections);
  }
  void OnRangefinders(double t, double lower, double upper, double roll, double pitch) override {
    sink_->OnRangefinders(t, lower, upper, roll, pitch);
    recorder_->OnAltitude(t, lower, upper, loop_->pipeline().altitude(), z_);
  }
  void OnLidarMode(bool sensitivity) override {
    sensitivity_ = sensitivity;
    sink_->OnLidarMode(sensitivity);
  }
  void CountFault(InputFault fault, std::int64_t n) override { sink_->CountFault(fault, n); }

  Driver* inner_;
  runtime::EngineLoop* loop_;
  report::FlightRecorder* recorder_;
  const runtime::EngineRunner* runner_ = nullptr;
  SensorSink* sink_ = nullptr;
  bool sensitivity_ = false;
  double z_ = 0.0;
  FaultCounts faults_recorded_;
};

// The engine on an LCM driver, with a report recorded when one is asked for.
struct LcmFlight {
  LcmFlight(const RunOptions& o, lcm::LCM* out)
      : options(o), driver(o.lcm, out), loop(o.loop), recording(&driver, &loop, &recorder),
        runner(&loop, o.report.empty() ? static_cast<Driver*>(&driver) : &recording, o.runner) {
    recording.SetRunner(&runner);
    ApplyEngineConfig(o.engine, &loop);  // --config: uavm.WallFollower{} defaults
    if (!o.world.empty()) {
      try {
        const sim::World w = sim::LoadWorldFile(o.world);
        world_name = w.name;
        if (!o.report.empty()) MapOfWorld(w, &recorder);
      } catch (const sim::WorldError&) {  // checked when the options were read
      }
    }
  }
  bool WriteReport(const Json& json, const std::string& what, std::string* error) {
    if (options.report.empty()) return true;
    const runtime::EngineRunnerSummary& r = runner.summary();
    std::vector<std::pair<std::string, std::string>> table = {
        {"success", r.finished && r.success ? "true" : "false"},
        {"finished", r.finished ? "true" : "false"},
        {"message", r.message},
        {"mission", options.loop.mission},
        {"input messages", std::to_string(driver.accepted())},
        {"ticks", std::to_string(r.ticks)},
        {"data_time_s", std::to_string(r.data_seconds)},
        {"failsafe_ticks", std::to_string(r.failsafe_ticks)},
        {"mission_errors", std::to_string(loop.host().errors())}};
    for (int k = 0; k < static_cast<int>(InputFault::kCount); ++k)
      table.push_back({std::string("fault: ") + ToString(static_cast<InputFault>(k)), std::to_string(r.faults.count[k])});
    const report::FlightRecord record = recorder.Finish(loop.pipeline().estimator(), table, what);
    std::ofstream out(options.report + "/summary.json");
    out << json.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
    if (!out) {
      *error = options.report + "/summary.json: cannot write";
      return false;
    }
    if (!WriteEffectiveConfig(options.report, Effective(), error)) return false;  // config.lua
    return report::WriteReport(record, options.report, error);
  }

  lua::EngineConfig Effective() const { return EffectiveEngineConfig(options.engine, loop.config()); }

  const RunOptions& options;
  std::string world_name;
  lcmio::LcmDriver driver;
  runtime::EngineLoop loop;
  report::FlightRecorder recorder;
  RecordingDriver recording;
  runtime::EngineRunner runner;
};

}  // namespace

std::string LoadRunConfig(const std::string& path, bool keep_mode, bool keep_apriori, bool keep_bumper, RunOptions* o) {
  std::string error;
  if (!lua::LoadEngineConfigFile(path, &o->engine, &error)) return error;
  runtime::EngineLoopConfig& c = o->loop;
  const runtime::EngineLoopConfig given = c;  // what the command line set
  ApplyEngineConfig(o->engine, &c);
  ApplyEngineConfig(o->engine, &o->runner);
  if (keep_mode) c.mode = given.mode;
  if (keep_apriori) c.apriori = given.apriori;
  if (keep_bumper) c.bumper_enabled = given.bumper_enabled;
  return "";
}

void PublishConfigLog(lcm::LCM* lcm, const std::string& config_lua) {
  uavm_lcm::log_line_t l{};
  l.utime = 0;
  l.level = 0;
  l.source = "config";
  l.text = config_lua;
  lcm->publish(lcmio::kLog, &l);
}

int RunEngineOnLcm(const RunOptions& o, const volatile bool* stop, Json* json, std::string* error) {
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    *error = "cannot open LCM at '" + o.url + "'";
    return 2;
  }
  LcmFlight flight(o, &lcm);
  flight.driver.Listen(&lcm);
  runtime::EngineRunner& runner = flight.runner;
  if (!runner.Start(error)) return 2;
  PublishConfigLog(&lcm, lua::EffectiveConfigLua(flight.Effective()));  // the log carries what flew
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&](std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  if (!o.quiet) std::fprintf(stderr, "[uavm run]: listening on %s for %s\n", o.url.c_str(), lcmio::kOdometry);
  // The prompt into the engine, answered between ticks (uavm attach SOCKET).
  runtime::ReplServer server;
  std::unique_ptr<runtime::ReplEvaluator> evaluator;
  if (!o.socket.empty()) {
    runtime::ReplListenOptions listen;
    listen.unix_path = o.socket;
    if (!server.Listen(listen, error)) return 2;
    evaluator = std::make_unique<runtime::ReplEvaluator>(&flight.loop);
    if (!o.quiet) std::fprintf(stderr, "[uavm run]: attach with: uavm attach %s\n", server.address().c_str());
  }
  ProgressLine progress(!o.quiet);
  std::string unfinished = "interrupted before the mission finished";
  while (!(stop && *stop)) {
    runner.Step();
    if (evaluator) server.Serve(evaluator.get(), 0.005);
    if (runner.summary().finished) break;
    progress.Update(flight.loop.host().StateName(), runner.summary().data_seconds);
    if (o.time_limit_s > 0 && elapsed(wall0) > o.time_limit_s) {
      char why[96];
      std::snprintf(why, sizeof why, "time limit of %g s (wall) reached before the mission finished", o.time_limit_s);
      unfinished = why;
      break;
    }
    if (!runner.summary().start_error.empty()) {
      *error = runner.summary().start_error;
      return 2;
    }
  }
  progress.Clear();
  *json = SummaryJson(o, runner, flight.driver.accepted(), elapsed(wall0), flight.world_name, unfinished);
  if (!flight.WriteReport(*json, "uavm run on " + o.url, error)) return 2;
  return (*json)["success"].get<bool>() ? 0 : 1;
}

int ReplayLog(const RunOptions& o, Json* json, std::string* error) {
  lcm::LogFile log(o.log, "r");
  if (!log.good()) {
    *error = o.log + ": cannot open the LCM log";
    return 2;
  }
  std::unique_ptr<lcm::LCM> out;
  if (!o.url.empty()) {
    out = std::make_unique<lcm::LCM>(o.url);
    if (!out->good()) {
      *error = "cannot open LCM at '" + o.url + "'";
      return 2;
    }
  }
  LcmFlight flight(o, out.get());
  runtime::EngineRunner& runner = flight.runner;
  if (!runner.Start(error)) return 2;
  if (out) PublishConfigLog(out.get(), lua::EffectiveConfigLua(flight.Effective()));
  uavm_lcm::window_estimates_t recorded{};
  bool have_recorded = false;
  std::int64_t events = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++events;
    if (e->channel == lcmio::kWindowEstimates) {
      uavm_lcm::window_estimates_t m{};
      if (lcmio::DecodeRecordedEstimates(e->data, e->datalen, &m)) recorded = m, have_recorded = true;
      continue;
    }
    flight.driver.Push(e->channel, e->data, e->datalen);
    runner.Drain();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!runner.summary().start_error.empty()) {
    *error = runner.summary().start_error;
    return 2;
  }
  *json = SummaryJson(o, runner, flight.driver.accepted(), wall, flight.world_name,
                      "the log ended before the mission finished");
  // The estimates as they were recorded at the end against the replayed ones, by id.
  Json replay = {{"log", o.log}, {"log_events", events}};
  if (have_recorded) {
    double worst = 0.0;
    int compared = 0, missing = 0;
    for (const auto& r : recorded.estimates) {
      const WindowEstimate* e = flight.loop.pipeline().estimator().Find(r.id);
      if (!e) {
        ++missing;
        continue;
      }
      ++compared;
      worst = std::max(worst, std::hypot(std::hypot(e->x[0] - r.x[0], e->x[1] - r.x[1]), e->x[2] - r.x[2]));
    }
    replay["recorded_estimates"] = recorded.nestimates;
    replay["estimates_compared"] = compared;
    replay["estimates_missing"] = missing;
    replay["max_estimate_difference_m"] = Rounded(worst);
  }
  (*json)["replay"] = replay;
  if (!flight.WriteReport(*json, "uavm replay " + o.log, error)) return 2;
  return (*json)["success"].get<bool>() ? 0 : 1;
}

}  // namespace uavm::programs
