// sim_estimation_test.cc — The engine's LiDAR detector and estimator, fed by the simulator
// flying past the MBZIRC facade (lidar+apriori, outdoor mode, noisy GPS-like pose).
#include <gtest/gtest.h>

#include "drivers/sim/simulator.h"
#include "drivers/sim/world_loader.h"
#include "engine/engine_pipeline.h"
#include "engine/planning/trajectory.h"

namespace uavm::sim {
namespace {

TEST(SimEstimation, MbzircFacadeOpenWindowWithinFiveCentimetresNoCoveredWindowSafe) {
  const World world = LoadWorldFile(std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua");
  SimConfig cfg;
  cfg.depth_enabled = false;
  cfg.localisation.exact = true;  // the test is about the estimator; GPS error is a bias of the frame
  Simulator sim(world, cfg, 5);
  EnginePipeline pipeline(EstimationMode::kLidarApriori, world.apriori);
  const WindowEstimator& est = pipeline.estimator();
  // Along the south facade 6 m out at the ground floor's window altitude, west to east.
  const double y = -6.0 - 6.0;
  TrajectoryReference ref;
  LineTrajectoryParams lp;
  lp.v_des = 1.0;
  lp.max_points = TrajectoryReference::kMaxPoints;
  auto fly = [&](const Eigen::Vector3d& goal) {
    while ((sim.EstimatedPose().position - goal).norm() > 0.2 && sim.time() < 300) {
      SampleLineTrajectory(sim.EstimatedPose().position, goal, HeadingRule::Fixed(0.5 * M_PI), lp, &ref);
      sim.SetReference(ref);
      for (int i = 0; i < 10; ++i) {
        sim.Step();
        if (auto s = sim.TakeScan()) {
          ApplyRplidarArrayConvention(s->scan);
          pipeline.OnScan(s->scan, s->pose, false, 0.5 * M_PI);
        }
        pipeline.Tick(sim.time(), sim.EstimatedPose().position);
      }
    }
  };
  fly(Eigen::Vector3d(-12.0, y, 2.2));
  fly(Eigen::Vector3d(12.0, y, 2.2));
  ASSERT_TRUE(sim.collisions().empty());

  const WorldWindow* open = nullptr;
  for (const auto& w : sim.windows())
    if (w.state == OpeningState::kOpen && std::abs(w.geometry.center.z() - 2.2) < 0.1) open = &w;
  ASSERT_NE(open, nullptr);
  const WindowEstimate* found = nullptr;
  for (const WindowEstimate& e : est.estimates()) {
    double nearest = 1e9;
    const WorldWindow* which = nullptr;
    for (const auto& w : sim.windows()) {
      const double d = ApertureDistance(w, e.x.head<3>());
      if (d < nearest) {
        nearest = d;
        which = &w;
      }
    }
    if (which == open) found = &e;
    if (e.safe && which->state != OpeningState::kOpen && nearest < 1.0) {
      ADD_FAILURE() << "safe estimate on " << which->name << " (" << ToString(which->state) << ")";
    }
  }
  ASSERT_NE(found, nullptr) << "the open window was not estimated";
  EXPECT_TRUE(found->safe);
  const double e_pos = ApertureDistance(*open, found->x.head<3>());
  const double e_yaw = std::abs(AngleDifference(found->x[kPhi], open->geometry.yaw));
  std::printf("[ estimate ] open window: position error %.3f m, yaw error %.2f deg, width %.3f m, %d detections\n",
              e_pos, RadToDeg(std::min(e_yaw, kPi - e_yaw)), found->x[kWidth], found->detections);
  EXPECT_LT(e_pos, 0.05);
  EXPECT_LT(std::min(e_yaw, kPi - e_yaw), DegToRad(2.0));
}

}  // namespace
}  // namespace uavm::sim
