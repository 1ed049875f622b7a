// sim_mission.cc — The simulator driving an EngineLoop (see sim_mission.h).
#include "programs/sim_mission.h"

#include <lua5.4/lua.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bindings/lua_engine_objects.h"
#include "drivers/sim/world_loader.h"
#include "programs/engine_config_apply.h"
#include "engine/common/angles.h"

namespace uavm::programs {

namespace {

runtime::EngineLoopConfig LoopConfig(const SimMissionOptions& o, const sim::World& world) {
  runtime::EngineLoopConfig c;
  ApplyEngineConfig(o.engine, &c);  // --config
  c.mode = o.mode;
  if (c.apriori.empty()) c.apriori = world.apriori;
  c.limits.fence_min = world.bounds_min;
  c.limits.fence_max = world.bounds_max;
  c.bumper_enabled = o.bumper;
  c.mission = o.mission;
  c.library_dirs = o.library_dirs;
  c.params = o.params;
  c.max_mission_errors = o.max_mission_errors;
  c.sandbox.call_budget_s = o.lua_budget;
  c.sandbox.memory_bytes = static_cast<std::size_t>(o.lua_memory_mb * 1024 * 1024);
  return c;
}

SimMission* TestApiSelf(lua_State* L) {
  return static_cast<SimMission*>(lua_touserdata(L, lua_upvalueindex(1)));
}

int SimTruthL(lua_State* L) {
  lua::PushPose(L, TestApiSelf(L)->simulator().TruePose());
  return 1;
}

int SimTimeL(lua_State* L) {
  lua_pushnumber(L, TestApiSelf(L)->simulator().time());
  return 1;
}

int SimSensorFaultL(lua_State* L) {
  const char* sensor = luaL_checkstring(L, 1);
  const double seconds = luaL_checknumber(L, 2);
  luaL_argcheck(L, std::isfinite(seconds) && seconds >= 0, 2, "seconds must be finite and >= 0");
  if (!TestApiSelf(L)->SensorFault(sensor, seconds))
    return luaL_argerror(L, 1, lua_pushfstring(L, "unknown sensor '%s' (lidar, depth)", sensor));
  return 0;
}

}  // namespace

SimMission::SimMission(const SimMissionOptions& options)
    : options_(options), world_(sim::LoadWorldFile(options.world)) {
  config_.depth_enabled = options.mode != EstimationMode::kLidarApriori;
  config_.depth.width = options.depth_w;
  config_.depth.height = options.depth_h;
  simulator_ = std::make_unique<sim::Simulator>(world_, config_, options.seed);
  driver_ = std::make_unique<sim::SimDriver>(simulator_.get());
  loop_ = std::make_unique<EngineLoop>(LoopConfig(options, world_));
  ApplyEngineConfig(options.engine, loop_.get());  // --config: uavm.WallFollower{} defaults
  runtime::EngineRunnerConfig rc;
  ApplyEngineConfig(options.engine, &rc);           // --config: input checks
  rc.status_every_ticks = 0;  // no ground station: the status is asked for when needed
  rc.echo_log = false;        // the log goes into the report and the summary
  Driver* driver = driver_.get();
  if (options.autopilot == "mavlink" || options.autopilot == "mavlink-ardupilot") {
    SimAutopilotOptions ao;
    if (options.autopilot == "mavlink-ardupilot") ao.flavor = mavlink::EndpointFlavor::kArduPilotCopter;
    autopilot_ = std::make_unique<SimAutopilotDriver>(driver_.get(), ao);
    driver = autopilot_.get();
  } else if (!options.autopilot.empty()) {
    throw sim::WorldError("unknown autopilot '" + options.autopilot + "' (mavlink, mavlink-ardupilot)");
  }
  runner_ = std::make_unique<runtime::EngineRunner>(loop_.get(), driver, rc);
  if (options.record) recorder_ = std::make_unique<SimRecorder>(world_);
  // The body's clearance is the bumper's radius: it keeps the centre that far from returns.
  ExploredAreaOptions eo;
  eo.clearance = loop_->config().bumper.radius;
  eo.body_half_height = config_.body_half.z();
  explored_ = std::make_unique<ExploredArea>(simulator_->scene(), eo);
}

void SimMission::RegisterTestApi() {
  lua_State* L = loop_->host().sandbox().L();
  static const luaL_Reg fns[] = {{"truth", SimTruthL}, {"time", SimTimeL}, {"sensor_fault", SimSensorFaultL}, {nullptr, nullptr}};
  lua_createtable(L, 0, 3);
  lua_pushlightuserdata(L, this);
  luaL_setfuncs(L, fns, 1);
  lua_setglobal(L, "sim");
}

bool SimMission::Start(std::string* error) {
  RegisterTestApi();
  wall0_ = std::chrono::steady_clock::now();
  return runner_->Start(error);
}

bool SimMission::SensorFault(const std::string& sensor, double seconds) {
  return driver_->Silence(sensor, simulator_->time() + seconds);
}

bool SimMission::Tick() {
  if (done()) return false;
  sim::Simulator& s = *simulator_;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  runner_->Step();
  // The engine's share of the tick (detectors, estimator, mission, command check), not
  // the simulator's physics and rendering.
  engine_s_ = std::chrono::duration<double>(Clock::now() - t0).count() - driver_->simulation_seconds();
  // ... of which up to the output (the rest, the collector's step, comes after it).
  output_s_ = runner_->last_sent_at() > t0
                  ? std::chrono::duration<double>(runner_->last_sent_at() - t0).count() - driver_->simulation_seconds()
                  : engine_s_;
  const MissionCommand& cmd = *runner_->last_output().command;
  truth_.OnTick(s, loop_->pipeline().estimator().estimates(), cmd.used_window, cmd.kind == MissionCommand::Kind::kHover,
                loop_->host().errors());
  if (driver_->taken().scan) explored_->OnScan(loop_->pipeline().lidar().scan(), driver_->taken().scan_truth);
  if (recorder_) {
    const sim::SimDriver::Taken& taken = driver_->taken();
    if (taken.scan) {
      recorder_->OnScan(loop_->pipeline().lidar().scan(), loop_->scan_pose());
      recorder_->OnLidarDetections(s.time(), loop_->pipeline().last_lidar_detections());
    }
    if (taken.depth) recorder_->OnDepthDetections(s.time(), loop_->pipeline().last_depth_detections());
    if (taken.passage)
      recorder_->Event(taken.passage_t, "passage",
                       std::string(sim::ToString(driver_->passage_log().back().direction)) + " through " +
                           taken.passage->name,
                       s.truth().position);
    recorder_->UsedWindow(cmd.used_window);
    RecordTick(cmd);
  }
  last_command_ = cmd;
  wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  return !done();
}

void SimMission::RecordTick(const MissionCommand& cmd) {
  sim::Simulator& s = *simulator_;
  lua::MissionHost& host = loop_->host();
  const double t = s.time();
  const Eigen::Vector3d p = s.truth().position;
  if (host.errors() > seen_errors_) {
    const std::string& e = host.last_error();
    recorder_->Event(t, "error", e.substr(0, e.find('\n')), p);
    seen_errors_ = host.errors();
  }
  const runtime::EngineLoopStats& st = loop_->stats();
  if (st.commands_refused > seen_refused_) recorder_->Event(t, "refused", st.last_refusal, p);
  if (st.trajectories_cut > seen_cut_) recorder_->Event(t, "cut", "trajectory cut short by the bumper", p);
  if (host.reloads() > seen_reloads_) recorder_->Event(t, "reload", host.path() + " reloaded", p);
  seen_refused_ = st.commands_refused, seen_cut_ = st.trajectories_cut, seen_reloads_ = host.reloads();
  for (; seen_log_ < host.log().size(); ++seen_log_) recorder_->Event(t, "log", host.log()[seen_log_], p);
  const std::string op = loop_->OperatorState();
  if (op != seen_operator_) recorder_->Event(t, "operator", op.empty() ? "resume: the mission flies" : op, p);
  seen_operator_ = op;
  if (cmd.finished) recorder_->Event(t, "finish", (cmd.success ? "success: " : "failure: ") + cmd.message, p);
  recorder_->OnCommand(cmd, s.truth().yaw, loop_->pipeline().altitude());
  const std::string state = recorder_->SampleDue(t) ? host.StateName() : std::string();
  recorder_->OnTick(s, loop_->pipeline(), state, driver_->taken().rangefinders);
}

report::FlightRecord SimMission::Record() const {
  if (!recorder_) return {};
  const SimSummary r = Summary();
  std::vector<std::pair<std::string, std::string>> table;
  auto num = [](double v, int digits = 3) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return std::string(buf);
  };
  table.push_back({"success", r.success ? "true" : "false"});
  table.push_back({"message", r.message});
  table.push_back({"collisions", std::to_string(r.collisions)});
  table.push_back({"min_clearance_m", num(r.min_clearance_m)});
  table.push_back({"sim_time_s", num(r.sim_time_s, 2)});
  table.push_back({"wall_time_s", num(r.wall_time_s, 3)});
  table.push_back({"real_time_factor", num(r.real_time_factor, 1)});
  table.push_back({"windows_entered", std::to_string(r.windows_entered) + " passages: " + r.PassageCounts()});
  std::string passages;
  for (const sim::Passage& p : r.passages)
    passages += std::string(passages.empty() ? "" : "; ") + sim::ToString(p.direction) + " through " + p.name + " at " + num(p.t, 1) + " s";
  table.push_back({"passages", passages.empty() ? "none" : passages});
  table.push_back({"false_safe_estimates", std::to_string(r.false_safe_estimates) + " of " + std::to_string(r.safe_estimates.size()) + " ever SAFE"});
  {
    std::string rooms;
    for (const RoomCoverage& c : r.explored.rooms)
      rooms += std::string(rooms.empty() ? "" : "; ") + "storey " + std::to_string(c.storey) + " room " +
               std::to_string(c.room) + " at (" + num(c.centre.x(), 1) + ", " + num(c.centre.y(), 1) + "): " +
               num(c.explored_m2, 1) + " of " + num(c.reachable_m2, 1) + " m2 = " + num(100 * c.fraction, 1) + " %";
    table.push_back({"explored", r.explored.rooms.empty() ? "no room entered"
                                                          : "mean " + num(100 * r.explored.mean_fraction, 1) +
                                                                " % of the reachable area per room; " + rooms});
  }
  table.push_back({"mode", ToString(options_.mode)});
  table.push_back({"seed", std::to_string(options_.seed)});
  table.push_back({"world", world_.name});
  table.push_back({"mission", options_.mission});
  table.push_back({"mission_errors", std::to_string(r.mission_errors)});
  table.push_back({"commands_refused", std::to_string(r.commands_refused)});
  table.push_back({"trajectories_cut", std::to_string(r.trajectories_cut)});
  for (std::size_t i = 0; i < r.windows.size(); ++i) {
    const WindowScore& w = r.windows[i];
    table.push_back({"window_errors[" + std::to_string(i) + "]",
                     w.window + " (" + w.state + ", estimate #" + std::to_string(w.estimate_id) + "): position " +
                         num(w.position_m) + " m, yaw " + num(w.yaw_rad, 4) + " rad, width " + num(w.width_m) +
                         " m, height " + num(w.height_m) + " m"});
  }
  return recorder_->Finish(*simulator_, loop_->pipeline().estimator(), std::move(table),
                           options_.mission.substr(options_.mission.find_last_of('/') + 1) + " in " + world_.name +
                               " (" + ToString(options_.mode) + ", seed " + std::to_string(options_.seed) + ")");
}

SimSummary SimMission::Summary() const {
  SimSummary r;
  const sim::Simulator& s = *simulator_;
  r.collisions = static_cast<int>(s.collisions().size());
  const runtime::EngineRunnerSummary& run = runner_->summary();
  r.finished = run.finished;
  r.success = run.finished && run.success && r.collisions == 0;
  r.message = run.finished ? run.message : stopped_by_.empty() ? "time limit reached" : stopped_by_;
  // A mission the engine abandoned (it kept hovering) did not run out of time: say why.
  if (!run.finished && stopped_by_.empty() && loop_->host().abandoned()) {
    const std::string& e = loop_->host().last_error();
    r.message = "time limit reached, the mission abandoned: " + e.substr(0, e.find('\n'));
  }
  r.mission_errors = loop_->host().errors();
  r.last_error = loop_->host().last_error();
  r.commands_refused = loop_->stats().commands_refused;
  r.trajectories_cut = loop_->stats().trajectories_cut;
  r.windows_entered = driver_->passages();
  r.passages = driver_->passage_log();
  r.collision_events = s.collisions();
  r.min_clearance_m = s.min_clearance();
  r.sim_time_s = s.time();
  r.wall_time_s = wall_s_;
  r.real_time_factor = wall_s_ > 0 ? s.time() / wall_s_ : 0.0;
  r.windows = truth_.WindowScores(s);
  for (const WindowScore& w : r.windows) {
    r.max_position_error = std::max(r.max_position_error, w.position_m);
    r.max_yaw_error = std::max(r.max_yaw_error, w.yaw_rad);
    r.used_closed_window = r.used_closed_window || w.state != "open";
  }
  r.safe_estimates = truth_.SafeEstimates();
  r.false_safe_estimates = truth_.FalseSafeCount();
  r.after_first_error = truth_.after_first_error();
  r.explored = explored_->Summary();
  r.world = world_.name;
  r.mission = options_.mission;
  r.mode = ToString(options_.mode);
  r.seed = options_.seed;
  return r;
}

namespace {
Json PassagesJson(const std::vector<sim::Passage>& passages) {
  Json a = Json::array();
  for (const sim::Passage& p : passages)
    a.push_back({{"window", p.name}, {"direction", sim::ToString(p.direction)}, {"t", Rounded(p.t)}});
  return a;
}
}  // namespace

std::string SimSummary::PassageCounts() const {
  int in = 0, out = 0, through = 0;
  for (const sim::Passage& p : passages)
    (p.direction == sim::Passage::Direction::kIn ? in : p.direction == sim::Passage::Direction::kOut ? out : through)++;
  if (in + out + through == 0) return "none";
  std::string s = std::to_string(in) + " in, " + std::to_string(out) + " out";
  if (through > 0) s += ", " + std::to_string(through) + " between rooms";
  return s;
}

Json SimSummary::ToJson() const {
  Json j = SummarySkeleton();
  j["success"] = success;
  j["collisions"] = collisions;
  j["min_clearance_m"] = Rounded(min_clearance_m);
  j["sim_time_s"] = Rounded(sim_time_s);
  j["wall_time_s"] = Rounded(wall_time_s);
  j["real_time_factor"] = Rounded(real_time_factor);
  j["windows_entered"] = windows_entered;
  j["mode"] = mode;
  j["seed"] = seed;
  j["window_errors"] = programs::ToJson(windows);
  j["false_safe_estimates"] = false_safe_estimates;
  j["message"] = message;
  j["finished"] = finished;
  j["world"] = world;
  j["mission"] = mission;
  j["mission_errors"] = mission_errors;
  j["commands_refused"] = commands_refused;
  j["trajectories_cut"] = trajectories_cut;
  j["passages"] = PassagesJson(passages);
  j["safe_estimates"] = programs::ToJson(safe_estimates);
  j["after_first_error"] = programs::ToJson(after_first_error);
  j["explored"] = programs::ToJson(explored);
  return j;
}

}  // namespace uavm::programs
