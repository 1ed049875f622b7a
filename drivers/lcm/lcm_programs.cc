// lcm_programs.cc — The engine live on LCM and over a log (see lcm_programs.h).
#include "drivers/lcm/lcm_programs.h"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <fstream>
#include <sys/stat.h>

#include "bindings/repl_evaluator.h"
#include "bindings/repl_server.h"
#include "bindings/sim_recorder.h"
#include "drivers/report/report_writer.h"
#include "drivers/sim/world_loader.h"
#include "uavm_lcm/window_estimates_t.hpp"

namespace uavm::lcmio {

namespace {

std::string FaultsJson(const FaultCounts& f) {
  std::string s = "{";
  for (int k = 0; k < static_cast<int>(Fault::kCount); ++k)
    s += std::string(k ? ", " : "") + "\"" + ToString(static_cast<Fault>(k)) + "\": " + std::to_string(f.count[k]);
  return s + "}";
}

std::string EstimatesJson(const WindowEstimator& est) {
  std::ostringstream s;
  s.precision(6);
  s << "[";
  for (std::size_t i = 0; i < est.estimates().size(); ++i) {
    const WindowEstimate& e = est.estimates()[i];
    s << (i ? ", " : "") << "{\"id\": " << e.id << ", \"x\": " << e.x[0] << ", \"y\": " << e.x[1] << ", \"z\": " << e.x[2]
      << ", \"yaw\": " << e.x[3] << ", \"width\": " << e.x[4] << ", \"height\": " << e.x[5]
      << ", \"safe\": " << (e.safe ? "true" : "false") << "}";
  }
  return s.str() + "]";
}

std::string SummaryJson(const LcmEngine& engine, double wall, const std::string& extra) {
  const LcmEngineSummary& r = engine.summary();
  const bool ok = r.finished ? r.success : true;
  std::ostringstream s;
  s.precision(6);
  s << "{\"success\": " << (ok ? "true" : "false") << ", \"finished\": " << (r.finished ? "true" : "false")
    << ", \"message\": \"" << r.message << "\", \"messages\": " << r.messages << ", \"ticks\": " << r.ticks
    << ", \"data_time_s\": " << r.data_seconds << ", \"wall_time_s\": " << wall
    << ", \"real_time_factor\": " << (wall > 0 ? r.data_seconds / wall : 0.0)
    << ", \"failsafe_ticks\": " << r.failsafe_ticks << ", \"faults\": " << FaultsJson(r.faults)
    << ", \"best_id\": " << const_cast<LcmEngine&>(engine).loop().pipeline().estimator().best_id()
    << ", \"estimates\": " << EstimatesJson(const_cast<LcmEngine&>(engine).loop().pipeline().estimator()) << extra << "}";
  return s.str();
}

// A report of an engine's run or replay: what it saw and did (no truth but the world's).
class Reporter {
 public:
  Reporter(const RunOptions& o, LcmEngine* engine) : options_(o) {
    if (o.report.empty()) return;
    if (!o.world.empty()) {
      try {
        MapOfWorld(sim::LoadWorldFile(o.world), &recorder_);
      } catch (const sim::WorldError&) {  // checked when the options were read
      }
    }
    engine->SetRecorder(&recorder_);
  }
  bool Write(LcmEngine& engine, const std::string& json, const std::string& what, std::string* error) {
    if (options_.report.empty()) return true;
    const LcmEngineSummary& r = engine.summary();
    std::vector<std::pair<std::string, std::string>> table = {
        {"success", r.finished ? (r.success ? "true" : "false") : "true"},
        {"finished", r.finished ? "true" : "false"},
        {"message", r.message},
        {"mission", options_.engine.loop.mission},
        {"input messages", std::to_string(r.messages)},
        {"ticks", std::to_string(r.ticks)},
        {"data_time_s", std::to_string(r.data_seconds)},
        {"failsafe_ticks", std::to_string(r.failsafe_ticks)},
        {"mission_errors", std::to_string(engine.loop().host().errors())}};
    for (int k = 0; k < static_cast<int>(Fault::kCount); ++k)
      table.push_back({std::string("fault: ") + ToString(static_cast<Fault>(k)), std::to_string(r.faults.count[k])});
    const report::FlightRecord record = recorder_.Finish(engine.loop().pipeline().estimator(), table, what);
    mkdir(options_.report.c_str(), 0755);
    std::ofstream(options_.report + "/summary.json") << json << "\n";
    return report::WriteReport(record, options_.report, error);
  }

 private:
  const RunOptions& options_;
  report::FlightRecorder recorder_;
};

struct RawHandler {
  LcmEngine* engine;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  void On(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    last = std::chrono::steady_clock::now();
    engine->OnMessage(channel, rbuf->data, static_cast<int>(rbuf->data_size));
  }
};

}  // namespace

int RunEngineOnLcm(const RunOptions& o, const volatile bool* stop, std::string* json, std::string* error) {
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    *error = "cannot open LCM at '" + o.url + "'";
    return 2;
  }
  LcmEngine engine(o.engine, &lcm);
  Reporter reporter(o, &engine);
  RawHandler handler{&engine};
  for (const char* ch : {kLaserScan, kDepthImage, kDepthDetections, kRangefinders, kOdometry})
    lcm.subscribe(ch, &RawHandler::On, &handler);
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&](std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  if (!o.quiet) std::fprintf(stderr, "[uavm run]: listening on %s for %s\n", o.url.c_str(), kOdometry);
  // The prompt into the engine, answered between messages (uavm attach SOCKET).
  ReplServer server;
  std::unique_ptr<ReplEvaluator> evaluator;
  if (!o.socket.empty()) {
    ReplListenOptions listen;
    listen.unix_path = o.socket;
    if (!server.Listen(listen, error)) return 2;
    evaluator = std::make_unique<ReplEvaluator>(&engine.loop());
    if (!o.quiet) std::fprintf(stderr, "[uavm run]: attach with: uavm attach %s\n", server.address().c_str());
  }
  while (!(stop && *stop)) {
    lcm.handleTimeout(20);
    if (evaluator) server.Serve(evaluator.get(), 0.005);
    engine.OnQuiet(elapsed(handler.last));
    if (engine.summary().finished) break;
    if (o.time_limit_s > 0 && elapsed(wall0) > o.time_limit_s) break;
    if (!engine.start_error().empty()) {
      *error = engine.start_error();
      return 2;
    }
  }
  *json = SummaryJson(engine, elapsed(wall0), "");
  if (!reporter.Write(engine, *json, "uavm run on " + o.url, error)) return 2;
  return engine.summary().finished && engine.summary().success ? 0 : 1;
}

int ReplayLog(const RunOptions& o, std::string* json, std::string* error) {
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
  LcmEngine engine(o.engine, out.get());
  Reporter reporter(o, &engine);
  uavm_lcm::window_estimates_t recorded{};
  bool have_recorded = false;
  std::int64_t events = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++events;
    if (e->channel == kWindowEstimates) {
      uavm_lcm::window_estimates_t m{};
      if (m.decode(e->data, 0, e->datalen) == e->datalen) recorded = m, have_recorded = true;
      continue;
    }
    engine.OnMessage(e->channel, e->data, e->datalen);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!engine.start_error().empty()) {
    *error = engine.start_error();
    return 2;
  }
  // The estimates as they were recorded at the end against the replayed ones, by id.
  std::ostringstream extra;
  extra.precision(6);
  extra << ", \"log_events\": " << events;
  if (have_recorded) {
    double worst = 0.0;
    int compared = 0, missing = 0;
    for (const auto& r : recorded.estimates) {
      const WindowEstimate* e = engine.loop().pipeline().estimator().Find(r.id);
      if (!e) {
        ++missing;
        continue;
      }
      ++compared;
      worst = std::max(worst, std::hypot(std::hypot(e->x[0] - r.x[0], e->x[1] - r.x[1]), e->x[2] - r.x[2]));
    }
    extra << ", \"recorded_estimates\": " << recorded.nestimates << ", \"estimates_compared\": " << compared
          << ", \"estimates_missing\": " << missing << ", \"max_estimate_difference_m\": " << worst;
  }
  *json = SummaryJson(engine, wall, extra.str());
  if (!reporter.Write(engine, *json, "uavm replay " + o.log, error)) return 2;
  return 0;
}

}  // namespace uavm::lcmio
