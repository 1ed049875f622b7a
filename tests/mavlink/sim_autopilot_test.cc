// sim_autopilot_test.cc — The MAVLink driver's faults flown in the simulator behind the
// PX4-like autopilot endpoint (programs/sim_autopilot.h): the whole thesis mission on the
// MBZIRC arena, the autopilot's heartbeat cut mid-flight, the pilot taking the vehicle out
// of OFFBOARD mid-flight.
#include <gtest/gtest.h>

#include <string>

#include "programs/sim_mission.h"

namespace uavm::programs {
namespace {

using mavlink::EndpointMode;

SimMissionOptions Options() {
  SimMissionOptions o;
  o.mission = std::string(UAVM_SOURCE_DIR) + "/missions/enter_explore_exit.lua";
  o.world = std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua";
  o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
  o.seed = 1;
  o.autopilot = "mavlink";
  return o;
}

void FlyFor(SimMission* sim, double seconds) {
  const double until = sim->simulator().time() + seconds;
  while (sim->simulator().time() < until - 1e-9) ASSERT_TRUE(sim->Tick()) << "the flight ended at " << sim->simulator().time();
}

double Moved(const Eigen::Vector3d& from, const SimMission& sim) { return (sim.simulator().truth().position - from).norm(); }

// Up and flying through the bridge: OFFBOARD entered on the (simulated) operator's request,
// the set-points arriving at the autopilot, the mission ticking.
void TakeOff(SimMission* sim) {
  std::string error;
  ASSERT_TRUE(sim->Start(&error)) << error;
  ASSERT_NE(sim->autopilot(), nullptr);
  FlyFor(sim, 8.0);
  SimAutopilotDriver& ap = *sim->autopilot();
  ASSERT_TRUE(ap.offboard_requested());
  ASSERT_EQ(ap.endpoint().mode(), EndpointMode::kOffboard);
  ASSERT_EQ(ap.HoldReason(), "");
  ASSERT_GT(ap.endpoint().setpoints_received(), 200u);  // >= 20 Hz for 8 s
  ASSERT_GT(sim->runner().summary().held_ticks, 0);   // paused until OFFBOARD at the start
  ASSERT_NE(ap.VehicleStatus().find("OFFBOARD armed"), std::string::npos) << ap.VehicleStatus();
}

TEST(SimAutopilot, WholeMissionSucceedsThroughTheBridge) {
  SimMission sim(Options());
  TakeOff(&sim);
  while (sim.Tick()) {
  }
  const SimSummary s = sim.Summary();
  EXPECT_TRUE(s.success) << s.message;
  EXPECT_EQ(s.windows_entered, 2);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(sim.autopilot()->endpoint().setpoints_refused(), 0u);
  EXPECT_EQ(sim.autopilot()->endpoint().offboard_timeouts(), 0u);
  EXPECT_GT(sim.autopilot()->driver().Status().obstacle_messages_sent, 100u);  // the scans shared
}

TEST(SimAutopilot, WholeMissionSucceedsBehindArduPilotCopter) {
  SimMissionOptions o = Options();
  o.autopilot = "mavlink-ardupilot";  // GUIDED; LOCAL_POSITION_NED + ATTITUDE paired into odometry
  SimMission sim(o);
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  while (sim.Tick()) {
  }
  const SimSummary s = sim.Summary();
  EXPECT_TRUE(s.success) << s.message;
  EXPECT_EQ(s.windows_entered, 2);
  EXPECT_NE(sim.autopilot()->VehicleStatus().find("GUIDED armed"), std::string::npos) << sim.autopilot()->VehicleStatus();
  EXPECT_EQ(sim.autopilot()->endpoint().setpoints_refused(), 0u);
}

TEST(SimAutopilot, HeartbeatLossHoldsTheMissionAndTheStatusSaysSo) {
  SimMission sim(Options());
  TakeOff(&sim);
  SimAutopilotDriver& ap = *sim.autopilot();
  ap.endpoint().SetSilent(true);  // the link from the autopilot is cut
  FlyFor(&sim, 1.0);
  const long ticks = sim.loop().stats().ticks;
  FlyFor(&sim, 2.0);  // stopped from flight speed (the vehicle comes back to the hold point)
  const Eigen::Vector3d held = sim.simulator().truth().position;
  FlyFor(&sim, 3.0);
  EXPECT_EQ(ap.HoldReason(), "autopilot heartbeat lost");
  EXPECT_NE(sim.runner().status().hold.find("heartbeat lost"), std::string::npos) << sim.runner().status().hold;
  EXPECT_NE(sim.runner().status().vehicle.find("heartbeat lost"), std::string::npos) << sim.runner().status().vehicle;
  EXPECT_EQ(sim.loop().stats().ticks, ticks) << "the mission ticked without an autopilot";
  EXPECT_LT(Moved(held, sim), 0.25) << "the vehicle did not hold";
  EXPECT_EQ(ap.driver().Status().faults[mavlink::BridgeFault::kHeartbeatLost], 1);
  EXPECT_GE(sim.runner().summary().faults[InputFault::kStaleOdometry], 1);
  // The link back: the mission goes on where it was, and still finishes.
  ap.endpoint().SetSilent(false);
  FlyFor(&sim, 2.0);
  EXPECT_EQ(ap.HoldReason(), "");
  EXPECT_GT(sim.loop().stats().ticks, ticks + 50);
  while (sim.Tick()) {
  }
  EXPECT_TRUE(sim.Summary().success) << sim.Summary().message;
}

TEST(SimAutopilot, StaleOdometryIsTheFailsafeHoverAsOnLcm) {
  SimMission sim(Options());
  TakeOff(&sim);
  SimAutopilotDriver& ap = *sim.autopilot();
  const int failsafe = sim.runner().summary().failsafe_ticks;
  ap.endpoint().SetOdometrySilent(true);  // the autopilot's estimator stops; its heartbeat goes on
  FlyFor(&sim, 1.0);
  const long ticks = sim.loop().stats().ticks;
  FlyFor(&sim, 2.0);
  const Eigen::Vector3d held = sim.simulator().truth().position;
  FlyFor(&sim, 2.0);
  EXPECT_EQ(ap.HoldReason(), "") << "the autopilot is there: this is the runner's failsafe, not a pause";
  EXPECT_EQ(ap.driver().Condition(), mavlink::BridgeCondition::kStaleOdometry);
  EXPECT_TRUE(sim.runner().last_output().failsafe);
  EXPECT_GT(sim.runner().summary().failsafe_ticks, failsafe + 200);
  EXPECT_EQ(sim.runner().summary().faults[InputFault::kStaleOdometry], 1);
  EXPECT_EQ(sim.loop().stats().ticks, ticks);
  EXPECT_LT(Moved(held, sim), 0.25);
  ap.endpoint().SetOdometrySilent(false);
  FlyFor(&sim, 1.0);
  EXPECT_FALSE(sim.runner().last_output().failsafe);
  EXPECT_GT(sim.loop().stats().ticks, ticks + 25);
}

TEST(SimAutopilot, LeavingOffboardPausesTheMissionAndNeverFightsThePilot) {
  SimMission sim(Options());
  TakeOff(&sim);
  SimAutopilotDriver& ap = *sim.autopilot();
  const std::uint64_t commands = ap.endpoint().commands_received();
  ap.endpoint().PilotSetsMode(EndpointMode::kManual, sim.simulator().time());  // the RC switch
  FlyFor(&sim, 1.5);  // the next heartbeat tells the bridge
  const long ticks = sim.loop().stats().ticks;
  FlyFor(&sim, 2.0);
  const Eigen::Vector3d held = sim.simulator().truth().position;
  FlyFor(&sim, 3.0);
  EXPECT_NE(ap.HoldReason().find("left OFFBOARD"), std::string::npos) << ap.HoldReason();
  EXPECT_NE(sim.runner().status().hold.find("left OFFBOARD"), std::string::npos) << sim.runner().status().hold;
  EXPECT_EQ(sim.loop().stats().ticks, ticks) << "the mission went on while the pilot flew";
  EXPECT_EQ(ap.endpoint().mode(), EndpointMode::kManual) << "the bridge took the vehicle back";
  EXPECT_EQ(ap.endpoint().commands_received(), commands) << "the bridge asked for a mode on its own";
  EXPECT_LT(Moved(held, sim), 0.25);
  EXPECT_EQ(ap.driver().Status().faults[mavlink::BridgeFault::kLeftControl], 1);
  // The operator hands it back explicitly: OFFBOARD again, the mission resumes.
  std::string why;
  ASSERT_TRUE(ap.driver().Request(mavlink::ModeRequest::kInControl, &why)) << why;
  FlyFor(&sim, 2.0);
  EXPECT_EQ(ap.endpoint().mode(), EndpointMode::kOffboard);
  EXPECT_EQ(ap.HoldReason(), "");
  EXPECT_GT(sim.loop().stats().ticks, ticks + 50);
}

}  // namespace
}  // namespace uavm::programs
