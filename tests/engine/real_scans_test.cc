// real_scans_test.cc — Every real scan of shared/data/real-scans through SEF + IEPF + Alg. 4.
//
// 1756 scans recorded by ground robots in three buildings (see that folder's README).
// They are not ours to ship: the test reads them where they lie and is skipped, saying
// so, when they are absent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "engine/perception/lidar_window_detector.h"
#include "tests/support/carmen_log.h"

namespace uavm {
namespace {

struct Totals {
  int scans = 0, rejected = 0, candidates = 0, detections = 0, scans_with_door = 0;
};

Totals RunFile(const std::string& path, int* beams_out) {
  std::vector<testing::CarmenScan> scans;
  std::string error;
  EXPECT_TRUE(testing::ReadCarmenLog(path, &scans, &error)) << error;
  LidarWindowDetector det;
  // Doorways: 0.9 m wide, 2 m high, centred 1 m up; the robots' lasers are ~0.3 m up,
  // so the scan plane passes through them. The robot is inside the building.
  const std::vector<AprioriWindow> doors = {{0.9, 2.0, 1.0}};
  Totals t;
  std::vector<LidarWindowDetection> out;
  for (const auto& s : scans) {
    ++t.scans;
    *beams_out = static_cast<int>(s.scan.ranges.size());
    if (!det.ProcessScan(s.scan)) {
      ++t.rejected;
      continue;
    }
    LidarScanContext ctx;
    ctx.uav = s.pose;
    ctx.uav.position.z() = 0.3;
    ctx.inside = true;
    out.clear();
    det.DetectStandalone(doors, ctx, &out);
    t.candidates += static_cast<int>(det.candidates().size());
    t.detections += static_cast<int>(out.size());
    t.scans_with_door += out.empty() ? 0 : 1;
    for (const auto& c : det.candidates()) {
      EXPECT_TRUE(c.point.allFinite());
      EXPECT_GE(c.beam, 0);
      EXPECT_LT(c.beam, det.scan().size());
    }
    for (const auto& d : out) {
      const LidarMeasurement m = d.Measurement();
      EXPECT_TRUE(std::isfinite(m.cx) && std::isfinite(m.cy) && std::isfinite(m.phi));
      EXPECT_NEAR(m.w, 0.9, det.params().w_tol + 1e-9);
      // The normal points away from the robot.
      const Eigen::Vector2d to_door(m.cx - s.pose.position.x(), m.cy - s.pose.position.y());
      EXPECT_GT(to_door.dot(Eigen::Vector2d(std::cos(m.phi), std::sin(m.phi))), 0.0);
    }
  }
  return t;
}

TEST(RealScans, AllScansThroughTheLidarDetector) {
  const std::string dir = testing::RealScansDir();
  if (dir.empty()) GTEST_SKIP() << "real scans not found (../shared/data/real-scans or $UAVM_REAL_SCANS)";
  int total = 0;
  for (const char* name : {"intel.log.gz", "aces.log.gz", "csail.log.gz"}) {
    int beams = 0;
    const Totals t = RunFile(dir + "/" + name, &beams);
    std::printf("[ real scans ] %-13s %4d scans of %3d beams: %6d candidates, %4d doorway detections in %4d scans\n",
                name, t.scans, beams, t.candidates, t.detections, t.scans_with_door);
    EXPECT_EQ(t.rejected, 0) << name;
    EXPECT_GT(t.candidates, t.scans) << name;  // offices are full of edges
    EXPECT_GT(t.scans_with_door, 0) << name;   // and of doorways
    total += t.scans;
  }
  EXPECT_EQ(total, 1756);
}

TEST(CarmenLog, MalformedLineNamesFileAndLine) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_bad.log";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(f, "# comment\nFLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.0 host 1.0\nFLASER 5 1.0 2.0\n");
  std::fclose(f);
  std::vector<testing::CarmenScan> scans;
  std::string error;
  EXPECT_FALSE(testing::ReadCarmenLog(path, &scans, &error));
  EXPECT_NE(error.find("bad.log:3:"), std::string::npos) << error;
  EXPECT_FALSE(testing::ReadCarmenLog(path + ".missing", &scans, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace uavm
