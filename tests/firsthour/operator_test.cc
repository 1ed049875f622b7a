// operator_test.cc — Host-level operator requests (hold, resume, land, home, abort) in any
// mission, the REPL's operator globals, ctx.landed, mission.params in use and the
// fail-fast option (--max-mission-errors).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <memory>

#include "drivers/report/report_writer.h"
#include "programs/sim_mission.h"
#include "runtime/engine_loop.h"
#include "runtime/repl_evaluator.h"

namespace uavm {
namespace {

using runtime::EngineLoop;
using runtime::EngineLoopConfig;
using runtime::OperatorMode;
using runtime::ReplEvaluator;
using runtime::TickInput;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kCounting = R"(
local M = { ticks = 0 }
function M.tick(ctx, cmd) M.ticks = M.ticks + 1; cmd:line({ x = ctx.pose.x + 1, y = ctx.pose.y, z = ctx.pose.z }) end
return M
)";

struct Loop {
  explicit Loop(const char* mission, int max_errors = 0) {
    EngineLoopConfig c;
    c.mission = Write("operator_mission.lua", mission);
    c.max_mission_errors = max_errors;
    c.limits.fence_min = {-100, -100, -1};
    c.limits.fence_max = {100, 100, 50};
    loop = std::make_unique<EngineLoop>(c);
    u.pose.position = {0, 0, 2};
    u.altitude = 2;
    u.range_down = 2;
    std::string error;
    EXPECT_TRUE(loop->Start(u, &error)) << error;
  }
  const MissionCommand& Tick() {
    u.t += 0.02;
    return loop->Tick(u);
  }
  long MissionTicks() {
    ReplEvaluator repl(loop.get());
    return std::stol(repl.Evaluate("mission.ticks").output);
  }
  std::unique_ptr<EngineLoop> loop;
  TickInput u;
};

TEST(Operator, HoldPausesTheMissionAndResumeHandsBack) {
  Loop f(kCounting);
  EXPECT_EQ(f.Tick().kind, MissionCommand::Kind::kTrajectory);
  EXPECT_EQ(f.loop->Operator("hold"), "");
  EXPECT_EQ(f.loop->OperatorState(), "hold");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(f.Tick().kind, MissionCommand::Kind::kHover);
  EXPECT_EQ(f.MissionTicks(), 1);  // not ticked while held
  EXPECT_EQ(f.loop->Operator("resume"), "");
  EXPECT_EQ(f.Tick().kind, MissionCommand::Kind::kTrajectory);
  EXPECT_EQ(f.MissionTicks(), 2);
  EXPECT_NE(f.loop->Operator("resume").find("flying already"), std::string::npos);
  EXPECT_NE(f.loop->Operator("jump").find("unknown operator request 'jump'"), std::string::npos);
}

TEST(Operator, AbortFinishesWithFailureAndHovers) {
  Loop f(kCounting);
  f.Tick();
  EXPECT_EQ(f.loop->Operator("abort"), "");
  const MissionCommand& c = f.Tick();
  EXPECT_TRUE(c.finished);
  EXPECT_FALSE(c.success);
  EXPECT_EQ(c.message, "aborted by the operator");
  EXPECT_EQ(c.kind, MissionCommand::Kind::kHover);
  EXPECT_NE(f.loop->Operator("resume").find("has finished"), std::string::npos);
  EXPECT_NE(f.loop->Operator("land").find("has finished"), std::string::npos);
}

TEST(Operator, LandDescendsToTheLandingHeightThenFinishes) {
  Loop f(kCounting);
  f.Tick();
  EXPECT_EQ(f.loop->Operator("land"), "");
  const MissionCommand& c = f.Tick();
  ASSERT_EQ(c.kind, MissionCommand::Kind::kTrajectory);
  EXPECT_NEAR(c.trajectory.back().z, lua::kLandHeight, 1e-9);  // 2 m over the ground: down to 0.35 m
  EXPECT_NEAR(c.trajectory.back().x, 0.0, 1e-9);
  EXPECT_FALSE(c.finished);
  f.u.pose.position.z() = 0.36, f.u.range_down = 0.36;  // down
  EXPECT_TRUE(EngineLoop::Landed(f.u));
  const MissionCommand& down = f.Tick();
  EXPECT_TRUE(down.finished);
  EXPECT_FALSE(down.success);
  EXPECT_EQ(down.message, "landed on the operator's request");
  EXPECT_EQ(f.loop->OperatorState(), "landed");
  f.u.velocity.z() = -0.3;  // still descending: not landed
  EXPECT_FALSE(EngineLoop::Landed(f.u));
}

TEST(Operator, FailFastAfterNErrorsInARow) {
  const char* erring = R"(
local M = { n = 0 }
function M.tick(ctx, cmd) M.n = M.n + 1; if M.n % 4 ~= 0 then error("bad tick") end; cmd:hover() end
return M
)";
  {
    // Errors in 3 of 4 ticks: never 4 in a row.
    Loop f(erring, 4);
    for (int i = 0; i < 40; ++i) EXPECT_FALSE(f.Tick().finished);
  }
  Loop f(erring, 3);
  f.Tick(), f.Tick();
  const MissionCommand& c = f.Tick();
  ASSERT_TRUE(c.finished);
  EXPECT_FALSE(c.success);
  EXPECT_NE(c.message.find("failed 3 ticks in a row"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("bad tick"), std::string::npos) << c.message;
  EXPECT_EQ(f.Tick().kind, MissionCommand::Kind::kHover);
}

TEST(OperatorRepl, GlobalsStatusAndRequestWithoutAMissionRequest) {
  Loop f(kCounting);
  f.Tick();
  ReplEvaluator repl(f.loop.get());
  const runtime::ReplResult held = repl.Evaluate("hold()");
  EXPECT_EQ(held.status, runtime::ReplResult::Status::kOk);
  EXPECT_NE(held.output.find("operator: hold"), std::string::npos) << held.output;
  EXPECT_EQ(f.loop->operator_mode(), OperatorMode::kHold);
  EXPECT_EQ(repl.Evaluate("status().operator").output, "\"hold\"\n");
  EXPECT_EQ(repl.Evaluate("resume()").status, runtime::ReplResult::Status::kOk);
  EXPECT_EQ(repl.Evaluate("status().operator").output, "nil\n");
  const runtime::ReplResult cancel = repl.Evaluate("request(\"cancel\")");
  EXPECT_EQ(cancel.status, runtime::ReplResult::Status::kError);
  EXPECT_NE(cancel.output.find("takes no requests"), std::string::npos) << cancel.output;
  EXPECT_NE(cancel.output.find("hold()"), std::string::npos) << cancel.output;
  EXPECT_EQ(repl.Evaluate("resume()").status, runtime::ReplResult::Status::kError);
  EXPECT_NE(repl.Evaluate("help()").output.find("home()"), std::string::npos);
  EXPECT_EQ(repl.Evaluate("ctx.landed").output, "false\n");
}

// In the simulator: the desert hut's start (-6, -9, 1).
struct Flight {
  explicit Flight(const std::string& mission, std::vector<std::pair<std::string, std::string>> params = {}) {
    programs::SimMissionOptions o;
    o.mission = mission;
    o.world = std::string(UAVM_SOURCE_DIR) + "/examples/worlds/desert_hut.lua";
    o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
    o.params = std::move(params);
    o.time_limit = 120;
    o.record = true;
    sim = std::make_unique<programs::SimMission>(o);
    std::string error;
    EXPECT_TRUE(sim->Start(&error)) << error;
  }
  void FlyUntil(double t) {
    while (sim->simulator().time() < t && sim->Tick()) {
    }
  }
  std::unique_ptr<programs::SimMission> sim;
};

TEST(OperatorFlight, HomeFliesBackAboveTheStartAndLands) {
  Flight f(Write("operator_away.lua", R"(
local M = {}
function M.tick(ctx, cmd) cmd:line({ x = -8.5, y = -9, z = 1.6 }, { speed = 0.8 }) end
return M
)"));
  f.FlyUntil(8);
  const Eigen::Vector3d away = f.sim->simulator().TruePose().position;
  ASSERT_GT((away - Eigen::Vector3d(-6, -9, 1)).head<2>().norm(), 2.0) << away.transpose();
  EXPECT_EQ(f.sim->loop().Operator("home"), "");
  f.FlyUntil(100);
  const programs::SimSummary s = f.sim->Summary();
  EXPECT_TRUE(s.finished);
  EXPECT_FALSE(s.success);
  EXPECT_EQ(s.message, "returned home and landed on the operator's request");
  const Eigen::Vector3d end = f.sim->simulator().TruePose().position;
  EXPECT_LT((end - Eigen::Vector3d(-6, -9, 0)).head<2>().norm(), 0.4) << end.transpose();
  EXPECT_LT(end.z(), 0.6) << end.transpose();
  EXPECT_EQ(s.collisions, 0);
  EXPECT_TRUE(EngineLoop::Landed(f.sim->loop().last_uav()));
  // The report has the request among its events, and flight.csv the way home.
  const report::FlightRecord r = f.sim->Record();
  bool asked = false;
  for (const report::Event& e : r.events) asked = asked || (e.kind == "operator" && e.text == "home:fly");
  EXPECT_TRUE(asked);
  const std::string csv = report::FlightCsv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,x,y,z,yaw,estimate_x,estimate_y,estimate_z,reference_x,reference_y,reference_z,command,state,altitude,"
            "lidar_mode");
  EXPECT_NE(csv.find(",trajectory,\"(mission has no M.state)\","), std::string::npos);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), r.path.size() + 1);
}

TEST(OperatorFlight, LandInTheInteractiveMissionAndItsParamsInUse) {
  Flight f(std::string(UAVM_SOURCE_DIR) + "/missions/interactive.lua", {{"v_goto", "0.8"}});
  f.FlyUntil(2);
  ReplEvaluator repl(&f.sim->loop());
  EXPECT_EQ(repl.Evaluate("mission.params.v_goto").output, "0.8\n");  // the value in use, not the default 0.5
  EXPECT_EQ(repl.Evaluate("mission.params.reach").output, "0.2\n");
  EXPECT_EQ(repl.Evaluate("land()").status, runtime::ReplResult::Status::kOk);
  f.FlyUntil(60);
  const programs::SimSummary s = f.sim->Summary();
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.message, "landed on the operator's request");
  EXPECT_LT(f.sim->simulator().TruePose().position.z(), 0.6);
  EXPECT_GT(f.sim->simulator().time(), 4.0);   // 0.65 m down at 0.3 m/s after 2 s
  EXPECT_LT(f.sim->simulator().time(), 15.0);  // not the time limit
  EXPECT_EQ(repl.Evaluate("ctx.landed").output, "true\n");
}

}  // namespace
}  // namespace uavm
