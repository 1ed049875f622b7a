// sim_mission.cc — The simulator driving an EngineLoop (see sim_mission.h).
#include "bindings/sim_mission.h"

#include <lua5.4/lua.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bindings/lua_engine_objects.h"
#include "drivers/sim/world_loader.h"
#include "engine/common/angles.h"

namespace uavm {

namespace {

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (c == '\n') out += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) out += ' ';
    else out += c;
  }
  return out + "\"";
}

EngineLoopConfig LoopConfig(const SimMissionOptions& o, const sim::World& world) {
  EngineLoopConfig c;
  c.mode = o.mode;
  c.apriori = world.apriori;
  c.limits.fence_min = world.bounds_min;
  c.limits.fence_max = world.bounds_max;
  c.bumper_enabled = o.bumper;
  c.mission = o.mission;
  c.library_dirs = o.library_dirs;
  c.params = o.params;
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
  loop_ = std::make_unique<EngineLoop>(LoopConfig(options, world_));
  steps_per_tick_ = std::max(1, static_cast<int>(std::lround(kTick / config_.physics_dt)));
  side_.resize(simulator_->windows().size());
  for (std::size_t i = 0; i < side_.size(); ++i)
    side_[i] = WindowSide(simulator_->windows()[i], simulator_->truth().position);
}

double SimMission::WindowSide(const sim::WorldWindow& w, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d n(std::cos(w.geometry.yaw), std::sin(w.geometry.yaw), 0.0);
  return n.dot(p - w.geometry.center);
}

TickInput SimMission::Now() const {
  TickInput u;
  u.t = simulator_->time();
  u.pose = simulator_->EstimatedPose();
  u.velocity = simulator_->EstimatedVelocity();
  u.altitude = simulator_->FilteredAltitude();
  u.lidar_mode = ToString(simulator_->lidar_mode());
  return u;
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
  return loop_->Start(Now(), error);
}

bool SimMission::SensorFault(const std::string& sensor, double seconds) {
  const double until = simulator_->time() + seconds;
  if (sensor == "lidar") lidar_silent_until_ = until;
  else if (sensor == "depth") depth_silent_until_ = until;
  else return false;
  return true;
}

bool SimMission::Tick() {
  if (done()) return false;
  sim::Simulator& s = *simulator_;
  using Clock = std::chrono::steady_clock;
  Clock::duration engine{};
  for (int i = 0; i < steps_per_tick_; ++i) {
    s.Step();
    if (auto scan = s.TakeScan(); scan && s.time() >= lidar_silent_until_) {
      ApplyRplidarArrayConvention(scan->scan);
      const auto t0 = Clock::now();
      loop_->OnScan(scan->scan, scan->pose, scan->mode == sim::LidarMode::kSensitivity);
      engine += Clock::now() - t0;
    }
    if (auto f = s.TakeDepthFrame(); f && s.time() >= depth_silent_until_) {
      const auto t0 = Clock::now();
      loop_->OnDepthFrame(f->image, f->intrinsics, f->camera);
      engine += Clock::now() - t0;
    }
    // Passages through open windows, from the truth.
    const Eigen::Vector3d p = s.truth().position;
    for (std::size_t k = 0; k < side_.size(); ++k) {
      const sim::WorldWindow& w = s.windows()[k];
      const double now = WindowSide(w, p);
      if (w.state == sim::OpeningState::kOpen && now * side_[k] < 0.0 &&
          sim::ApertureDistance(w, p) < 0.5 * std::min(w.geometry.width, w.geometry.height))
        ++windows_entered_;
      side_[k] = now;
    }
  }
  const auto t0 = Clock::now();
  const MissionCommand& cmd = loop_->Tick(Now());
  engine += Clock::now() - t0;
  engine_s_ = std::chrono::duration<double>(engine).count();
  if (cmd.lidar_indoor) s.SetLidarMode(*cmd.lidar_indoor ? sim::LidarMode::kSensitivity : sim::LidarMode::kStability);
  if (cmd.inside) s.SetInside(*cmd.inside);
  if (cmd.used_window >= 0) {
    if (const WindowEstimate* e = loop_->pipeline().estimator().Find(cmd.used_window)) {
      Used u{cmd.used_window, *e};
      // Estimates live in the frame of the UAV's localisation; scored in the true frame
      // they would carry the localisation error (GPS-like outside) as well. Shift by the
      // localisation error at this moment to score the estimator itself.
      u.estimate.x.head<3>() -= s.EstimatedPose().position - s.truth().position;
      used_.push_back(u);
    }
  }
  if (cmd.kind == MissionCommand::Kind::kTrajectory) s.SetReference(cmd.trajectory);
  else if (cmd.kind == MissionCommand::Kind::kHover) s.Hover();
  if (cmd.finished) {
    finished_ = true;
    success_ = cmd.success;
    message_ = cmd.message;
  }
  last_command_ = cmd;
  wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  return !done();
}

SimSummary SimMission::Summary() const {
  SimSummary r;
  const sim::Simulator& s = *simulator_;
  r.collisions = static_cast<int>(s.collisions().size());
  r.finished = finished_;
  r.success = finished_ && success_ && r.collisions == 0;
  r.message = finished_ ? message_ : "time limit reached";
  r.mission_errors = loop_->host().errors();
  r.commands_refused = loop_->stats().commands_refused;
  r.trajectories_cut = loop_->stats().trajectories_cut;
  r.windows_entered = windows_entered_;
  r.min_clearance_m = s.min_clearance();
  r.sim_time_s = s.time();
  r.wall_time_s = wall_s_;
  r.real_time_factor = wall_s_ > 0 ? s.time() / wall_s_ : 0.0;
  for (const Used& u : used_) {
    const WindowEstimate& est = u.estimate;
    const sim::WorldWindow* truth = nullptr;
    double best = 1e9;
    for (const auto& w : s.windows()) {
      const double d = sim::ApertureDistance(w, est.x.head<3>());
      if (d < best) best = d, truth = &w;
    }
    if (!truth) continue;
    double yaw = std::abs(AngleDifference(est.x[kPhi], truth->geometry.yaw));
    yaw = std::min(yaw, kPi - yaw);  // a window's normal may point either way
    WindowScore w;
    w.estimate_id = u.id;
    w.window = truth->name;
    w.state = sim::ToString(truth->state);
    w.position_m = best;
    w.yaw_rad = yaw;
    w.width_m = std::abs(est.x[kWidth] - truth->geometry.width);
    w.height_m = std::abs(est.x[kHeight] - truth->geometry.height);
    r.max_position_error = std::max(r.max_position_error, best);
    r.max_yaw_error = std::max(r.max_yaw_error, yaw);
    r.used_closed_window = r.used_closed_window || truth->state != sim::OpeningState::kOpen;
    r.windows.push_back(w);
  }
  return r;
}

std::string SimSummary::Json(const std::string& world, EstimationMode mode, unsigned long seed) const {
  std::ostringstream json;
  json.precision(6);
  json << "{\"success\": " << (success ? "true" : "false") << ", \"collisions\": " << collisions
       << ", \"min_clearance_m\": " << min_clearance_m << ", \"sim_time_s\": " << sim_time_s
       << ", \"wall_time_s\": " << wall_time_s << ", \"real_time_factor\": " << real_time_factor
       << ", \"windows_entered\": " << windows_entered << ", \"mode\": \"" << ToString(mode) << "\""
       << ", \"seed\": " << seed << ", \"world\": " << JsonString(world)
       << ", \"mission_errors\": " << mission_errors << ", \"commands_refused\": " << commands_refused
       << ", \"trajectories_cut\": " << trajectories_cut
       << ", \"message\": " << JsonString(message) << ", \"window_errors\": [";
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const WindowScore& w = windows[i];
    json << (i ? ", " : "") << "{\"window\": " << JsonString(w.window) << ", \"state\": \"" << w.state
         << "\", \"estimate_id\": " << w.estimate_id << ", \"position_m\": " << w.position_m
         << ", \"yaw_rad\": " << w.yaw_rad << ", \"width_m\": " << w.width_m << ", \"height_m\": " << w.height_m << "}";
  }
  json << "]}";
  return json.str();
}

}  // namespace uavm
