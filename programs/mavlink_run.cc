// mavlink_run.cc — The engine on a MAVLink autopilot with an RPLIDAR (see mavlink_run.h).
#include "programs/mavlink_run.h"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "drivers/mavlink/mavlink_driver.h"
#include "drivers/rplidar/rplidar_device.h"
#include "programs/progress_line.h"
#include "runtime/repl_evaluator.h"
#include "runtime/repl_server.h"

namespace uavm::programs {

namespace {

using mavlink::MavlinkDriver;

// The autopilot through the bridge, the RPLIDAR in process.
class AutopilotWithLidar : public Driver {
 public:
  AutopilotWithLidar(MavlinkDriver* autopilot, rplidar::RplidarDevice* lidar) : autopilot_(autopilot), lidar_(lidar) {}

  void Start(SensorSink* sink) override { autopilot_->Start(sink); }
  DriverStep Advance(SensorSink* sink) override {
    if (lidar_) {
      lidar_->Poll(autopilot_->now());
      if (auto s = lidar_->TakeScan()) {
        sink->OnLidarMode(s->sensitivity);
        if (const auto& o = autopilot_->last_odometry()) sink->OnScan(s->time_s, s->scan, o->pose, s->sensitivity);
        autopilot_->ShareScan(s->scan);
      }
    }
    return autopilot_->Advance(sink);
  }
  void Send(const EngineOutput& out) override {
    const MissionCommand& cmd = *out.command;
    if (lidar_ && cmd.lidar_indoor) {
      std::string why;
      if (!lidar_->RequestMode(*cmd.lidar_indoor ? "Sensitivity" : "Stability", autopilot_->now(), &why))
        std::fprintf(stderr, "[uavm run]: LiDAR mode: %s\n", why.c_str());
    }
    autopilot_->Send(out);
  }
  std::string HoldReason() const override { return autopilot_->HoldReason(); }
  std::string VehicleStatus() const override { return autopilot_->VehicleStatus(); }

 private:
  MavlinkDriver* autopilot_;
  rplidar::RplidarDevice* lidar_;
};

// One word of the operator's console; the answer for stderr.
std::string Operate(const std::string& word, MavlinkDriver* ap, runtime::EngineRunner& runner,
                    const rplidar::RplidarDevice* lidar) {
  std::string why;
  auto mode = [&](mavlink::ModeRequest r) {
    return ap->Request(r, &why) ? std::string("asked the autopilot for ") + mavlink::ToString(r) : "refused: " + why;
  };
  if (word == "offboard" || word == "guided") return mode(mavlink::ModeRequest::kInControl);
  if (word == "hold") return mode(mavlink::ModeRequest::kHold);
  if (word == "land") return mode(mavlink::ModeRequest::kLand);
  if (word == "return" || word == "rtl") return mode(mavlink::ModeRequest::kReturn);
  if (word == "arm" || word == "disarm")
    return ap->RequestArm(word == "arm", &why) ? "asked the autopilot to " + word : "refused: " + why;
  if (word == "status") {
    const mavlink::BridgeStatus s = ap->Status();
    std::ostringstream o;
    o << ap->VehicleStatus() << "; bridge " << mavlink::ToString(s.condition) << ", odometry age " << s.odometry_age_s
      << " s, set-points " << s.setpoints_sent << ", obstacle messages " << s.obstacle_messages_sent
      << "; last command " << s.last_command.what << " " << mavlink::ToString(s.last_command.phase)
      << "; mission " << (runner.summary().started ? runner.loop().host().StateName() : std::string("not started"));
    const std::string hold = ap->HoldReason();
    if (!hold.empty()) o << " (paused: " << hold << ")";
    if (lidar) o << "; LiDAR " << rplidar::ToString(lidar->Status().state) << " " << lidar->Status().mode << ", "
                 << lidar->Status().scans << " scans";
    return o.str();
  }
  return "unknown: '" + word + "' (offboard, hold, land, return, arm, disarm, status)";
}

// Whole lines from stdin without blocking; false once it is closed.
bool ReadLines(std::string* pending, std::vector<std::string>* lines) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return true;
  char buf[256];
  const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
  if (n <= 0) return false;
  pending->append(buf, static_cast<std::size_t>(n));
  for (std::size_t nl; (nl = pending->find('\n')) != std::string::npos;) {
    std::string line = pending->substr(0, nl);
    pending->erase(0, nl + 1);
    const auto b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
    if (b != std::string::npos) lines->push_back(line.substr(b, e - b + 1));
  }
  return true;
}

}  // namespace

std::string MavlinkSpec(const std::string& given) {
  if (given.rfind("udp:", 0) == 0 && given.rfind("udp://", 0) != 0) return "udp://" + given.substr(4);
  return given;
}

int RunEngineOnMavlink(const RunOptions& o, const MavlinkRunOptions& m, const volatile bool* stop, Json* json,
                       std::string* error) {
  std::unique_ptr<mavlink::ByteStream> link = mavlink::OpenTransport(MavlinkSpec(m.link), error);
  if (!link) {
    *error = "--mavlink " + *error;
    return 2;
  }
  std::unique_ptr<rplidar::RplidarDevice> lidar;
  if (!m.rplidar.empty()) {
    rplidar::RplidarConfig rc;
    rc.device = m.rplidar;
    rc.baud = m.rplidar_baud;
    lidar = rplidar::RplidarDevice::Open(rc, error);
    if (!lidar) {
      *error = "--rplidar " + *error;
      return 2;
    }
  }
  mavlink::MavlinkDriverConfig dc;
  MavlinkDriver autopilot(dc, link.get());
  AutopilotWithLidar driver(&autopilot, lidar.get());
  runtime::EngineLoop loop(o.loop);
  runtime::EngineRunner runner(&loop, &driver, o.runner);
  if (!o.quiet) std::fprintf(stderr, "[uavm run]: MAVLink on %s; waiting for the autopilot\n", link->Describe().c_str());
  if (!runner.Start(error)) return 2;
  runtime::ReplServer server;
  std::unique_ptr<runtime::ReplEvaluator> evaluator;
  if (!o.socket.empty()) {
    runtime::ReplListenOptions listen;
    listen.unix_path = o.socket;
    if (!server.Listen(listen, error)) return 2;
    evaluator = std::make_unique<runtime::ReplEvaluator>(&loop);
    if (!o.quiet) std::fprintf(stderr, "[uavm run]: attach with: uavm attach %s\n", server.address().c_str());
  }
  if (!o.quiet && m.console)
    std::fprintf(stderr, "[uavm run]: operator: offboard | hold | land | return | arm | disarm | status (one a line)\n");
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  bool console = m.console;
  std::string pending, hold, unfinished = "interrupted before the mission finished";
  while (!(stop && *stop)) {
    runner.Step();
    if (evaluator) server.Serve(evaluator.get(), 0.001);
    std::vector<std::string> words;
    if (console) console = ReadLines(&pending, &words);
    for (const std::string& w : words)
      std::fprintf(stderr, "[operator]: %s: %s\n", w.c_str(), Operate(w, &autopilot, runner, lidar.get()).c_str());
    if (!o.quiet && driver.HoldReason() != hold) {
      hold = driver.HoldReason();
      std::fprintf(stderr, "[uavm run]: %s; %s\n", hold.empty() ? "flying" : ("paused: " + hold).c_str(),
                   driver.VehicleStatus().c_str());
    }
    if (runner.summary().finished) break;
    if (!runner.summary().start_error.empty()) {
      *error = runner.summary().start_error;
      return 2;
    }
    if (o.time_limit_s > 0 && elapsed() > o.time_limit_s) {
      unfinished = "time limit reached before the mission finished";
      break;
    }
  }
  const runtime::EngineRunnerSummary& r = runner.summary();
  const mavlink::BridgeStatus s = autopilot.Status();
  Json j = SummarySkeleton();
  j["success"] = r.finished && r.success;
  j["wall_time_s"] = Rounded(elapsed());
  j["mode"] = ToString(o.loop.mode);
  j["message"] = r.finished ? r.message : unfinished;
  j["finished"] = r.finished;
  j["mission"] = o.loop.mission;
  j["mission_errors"] = loop.host().errors();
  j["commands_refused"] = loop.stats().commands_refused;
  j["trajectories_cut"] = loop.stats().trajectories_cut;
  Json faults = Json::object();
  for (int k = 0; k < static_cast<int>(mavlink::BridgeFault::kCount); ++k)
    faults[mavlink::ToString(static_cast<mavlink::BridgeFault>(k))] = s.faults.count[k];
  j["mavlink"] = {{"link", link->Describe()},
                  {"vehicle", autopilot.VehicleStatus()},
                  {"ticks", r.ticks},
                  {"held_ticks", r.held_ticks},
                  {"failsafe_ticks", r.failsafe_ticks},
                  {"setpoints_sent", s.setpoints_sent},
                  {"obstacle_messages_sent", s.obstacle_messages_sent},
                  {"faults", faults}};
  *json = j;
  return j["success"].get<bool>() ? 0 : 1;
}

}  // namespace uavm::programs
