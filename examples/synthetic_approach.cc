// synthetic_approach.cc — The engine's perception and estimation over a synthetic approach.
//
// A UAV flies past and towards a building facade with one open window and two windows
// closed by black covers. Each LiDAR scan (RPLIDAR outdoor mode, 13 Hz, noisy) and, in
// the realsense modes, each depth frame (15 Hz) goes through the detectors; the window
// estimator runs at 20 Hz. At the end the best estimate is compared with the truth.
// This stands in for `uavm sim` until the simulator and Lua missions exist.
//
//   uavm-demo [--mode lidar+apriori|realsense+lidar|realsense+lidar+apriori]
//             [--seed N] [--report DIR] [--quiet]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "drivers/synthetic/depth_scene.h"
#include "drivers/synthetic/planar_scene.h"
#include "engine/common/angles.h"
#include "engine/engine_pipeline.h"

using namespace uavm;

namespace {

struct Options {
  EstimationMode mode = EstimationMode::kLidarApriori;
  unsigned seed = 1;
  std::string report;
  bool quiet = false;
};

int Usage(const char* argv0, const std::string& error) {
  std::fprintf(stderr, "%s: %s\nusage: %s [--mode M] [--seed N] [--report DIR] [--quiet]\n", argv0,
               error.c_str(), argv0);
  return 2;
}

// The facade: the wall x = 0 facing -x (towards the UAV), 30 m long, 6 m high; three
// 2 x 2 m windows centred at 2.5 m, the middle one open. A room 5 m deep behind it.
struct World {
  synthetic::DepthScene scene3d;
  std::vector<bool> covered;  // per opening of the facade
  synthetic::SceneWall Facade() const { return scene3d.walls[0]; }
};

World MakeWorld() {
  World w;
  synthetic::SceneWall facade;
  facade.center = {0.0, 0.0, 3.0};
  facade.yaw = 0.0;  // normal +x, into the building
  facade.width = 30.0;
  facade.height = 6.0;
  // left = +y when looking along +x
  facade.openings = {{-6.0, 2.5, 2.0, 2.0}, {1.0, 2.5, 2.0, 2.0}, {8.0, 2.5, 2.0, 2.0}};
  w.covered = {true, false, true};
  w.scene3d.walls.push_back(facade);
  synthetic::SceneWall back;
  back.center = {5.0, 0.0, 3.0};
  back.yaw = 3.14159265358979;
  back.width = 30.0;
  back.height = 6.0;
  w.scene3d.walls.push_back(back);
  // The covers, 10 cm inside the facade: a surface to the depth camera (the LiDAR's
  // outdoor mode does not see them: they are black in the scan plane, see Slice).
  for (std::size_t k = 0; k < facade.openings.size(); ++k) {
    if (!w.covered[k]) continue;
    synthetic::SceneWall cover;
    cover.center = {0.1, facade.openings[k].offset, facade.openings[k].z_center};
    cover.yaw = 0.0;
    cover.width = facade.openings[k].width;
    cover.height = facade.openings[k].height;
    w.scene3d.walls.push_back(cover);
  }
  w.scene3d.ground = true;
  return w;
}

// The scan plane at altitude z through the 3D scene; covers are black.
std::vector<synthetic::PlanarSegment> Slice(const World& w, double z) {
  std::vector<synthetic::PlanarSegment> segs;
  // The facade and the back wall; the covers after them are black gaps of the facade here.
  for (std::size_t i = 0; i < 2; ++i) {
    const synthetic::SceneWall& wall = w.scene3d.walls[i];
    const Eigen::Vector2d left(-std::sin(wall.yaw), std::cos(wall.yaw));
    const Eigen::Vector2d c = wall.center.head<2>();
    const Eigen::Vector2d a = c - 0.5 * wall.width * left;
    std::vector<synthetic::Opening> gaps;
    for (std::size_t k = 0; k < wall.openings.size(); ++k) {
      const synthetic::WallOpening& o = wall.openings[k];
      if (std::abs(z - o.z_center) >= 0.5 * o.height) continue;
      const double mid = o.offset + 0.5 * wall.width;
      gaps.push_back({mid - 0.5 * o.width, mid + 0.5 * o.width, i == 0 && w.covered[k]});
    }
    synthetic::AddWall(&segs, a, c + 0.5 * wall.width * left, gaps);
  }
  return segs;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)name;
      return argv[++i];
    };
    if (a == "--mode") {
      const char* v = value("--mode");
      if (!v) return Usage(argv[0], "--mode needs a value");
      auto m = ParseEstimationMode(v);
      if (!m) return Usage(argv[0], std::string("unknown mode '") + v + "'");
      opt.mode = *m;
    } else if (a == "--seed") {
      const char* v = value("--seed");
      char* end = nullptr;
      if (!v) return Usage(argv[0], "--seed needs a value");
      opt.seed = static_cast<unsigned>(std::strtoul(v, &end, 10));
      if (*end) return Usage(argv[0], std::string("--seed: not a number '") + v + "'");
    } else if (a == "--report") {
      const char* v = value("--report");
      if (!v) return Usage(argv[0], "--report needs a directory");
      opt.report = v;
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (a == "--help" || a == "-h") {
      std::printf(
          "uavm-demo: window detection and estimation over a synthetic approach.\n"
          "  --mode M      realsense+lidar | realsense+lidar+apriori | lidar+apriori (default)\n"
          "  --seed N      noise seed (default 1)\n"
          "  --report DIR  write summary.json and estimates.csv into DIR\n"
          "  --quiet       only the JSON summary\n"
          "example: uavm-demo --mode realsense+lidar --seed 3 --report /tmp/demo\n");
      return 0;
    } else {
      return Usage(argv[0], "unknown argument '" + a + "'");
    }
  }

  const World world = MakeWorld();
  const WindowGeometry truth = world.Facade().Window(1);
  std::vector<AprioriWindow> apriori = {{2.0, 2.0, 2.5}};
  EnginePipeline pipeline(opt.mode, apriori);
  const WindowEstimator& estimator = pipeline.estimator();
  std::mt19937_64 rng(opt.seed);
  synthetic::PlanarScannerModel scanner = synthetic::PlanarScannerModel::Stability();
  scanner.range_noise_sigma = 0.01;
  const int img_w = 160, img_h = 90;
  const CameraIntrinsics k = CameraIntrinsics::FromFov(img_w, img_h, DegToRad(87.0));

  // Fly along the facade 8 m out, then turn in towards the open window to 3 m.
  const Eigen::Vector3d p0(-8.0, -10.0, 2.5), p1(-8.0, 1.0, 2.5), p2(-3.0, 1.0, 2.5);
  const double v = 1.0, t1 = (p1 - p0).norm() / v, t2 = t1 + (p2 - p1).norm() / v;
  const double dt = 0.01;
  std::vector<std::string> csv;
  csv.push_back("t,x,y,id,safe,cx,cy,cz,phi,w,h,var_cx,var_cy");
  int scans = 0, frames = 0, lidar_count = 0, depth_count = 0;
  double next_scan = 0.0, next_frame = 0.0, next_step = 0.0, next_print = 0.0;
  for (double t = 0.0; t <= t2 + 3.0; t += dt) {
    Pose uav;
    uav.position = t < t1 ? p0 + (p1 - p0) * (t / t1) : t < t2 ? p1 + (p2 - p1) * ((t - t1) / (t2 - t1)) : p2;
    uav.yaw = 0.0;  // facing the facade
    if (t >= next_scan) {
      next_scan += 1.0 / 13.0;
      ++scans;
      const LaserScan scan = synthetic::CastPlanarScan(Slice(world, uav.position.z()), uav, scanner, &rng);
      pipeline.OnScan(scan, uav, false, 0.0);  // the building is towards +x
      lidar_count += static_cast<int>(pipeline.last_lidar_detections().size());
    }
    if (opt.mode != EstimationMode::kLidarApriori && t >= next_frame) {
      next_frame += 1.0 / 15.0;
      ++frames;
      const CameraPose cam = CameraPose::FromUav(uav);
      const DepthImage img = synthetic::RenderDepth(world.scene3d, k, img_w, img_h, cam, 10.0, 0.002, &rng);
      pipeline.OnDepthFrame(img, k, cam);
      depth_count += static_cast<int>(pipeline.last_depth_detections().size());
    }
    if (t >= next_step) {
      next_step += 1.0 / estimator.params().rate_hz;
      pipeline.Tick(t, uav.position);
      for (const WindowEstimate& e : estimator.estimates()) {
        char line[256];
        std::snprintf(line, sizeof line, "%.2f,%.3f,%.3f,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f", t,
                      uav.position.x(), uav.position.y(), e.id, e.safe ? 1 : 0, e.x[0], e.x[1], e.x[2], e.x[3],
                      e.x[4], e.x[5], e.P(0, 0), e.P(1, 1));
        csv.push_back(line);
      }
    }
    if (!opt.quiet && t >= next_print) {
      next_print += 2.0;
      const WindowEstimate* best = estimator.Best();
      std::printf("t=%5.1f s  uav (%6.2f, %6.2f)  estimates %zu  best %s\n", t, uav.position.x(),
                  uav.position.y(), estimator.estimates().size(),
                  best ? ("#" + std::to_string(best->id)).c_str() : "-");
    }
  }

  const WindowEstimate* best = estimator.Best();
  double e_pos = -1, e_yaw = -1, e_w = -1, e_h = -1;
  bool success = false;
  if (best) {
    e_pos = (best->x.head<3>() - truth.center).norm();
    e_yaw = std::abs(AngleDifference(best->x[kPhi], truth.yaw));
    e_yaw = std::min(e_yaw, kPi - e_yaw);  // the normal may point either way
    e_w = std::abs(best->x[kWidth] - truth.width);
    e_h = std::abs(best->x[kHeight] - truth.height);
    success = e_pos < 0.10 && e_yaw < DegToRad(3.0);
  }
  int safe_on_covered = 0;
  for (const WindowEstimate& e : estimator.estimates()) {
    for (int i : {0, 2}) {
      if (e.safe && (e.x.head<2>() - world.Facade().Window(i).center.head<2>()).norm() < 1.0) ++safe_on_covered;
    }
  }
  success = success && safe_on_covered == 0;
  if (!opt.quiet) {
    std::printf("\nestimates at the end:\n  id  safe     cx      cy      cz     phi[deg]   w      h    dets\n");
    for (const WindowEstimate& e : estimator.estimates()) {
      std::printf("  %2d  %-4s %7.3f %7.3f %7.3f %8.2f %6.3f %6.3f %5d%s\n", e.id, e.safe ? "yes" : "no", e.x[0],
                  e.x[1], e.x[2], RadToDeg(e.x[3]), e.x[4], e.x[5], e.detections,
                  best && best->id == e.id ? "  <- best" : "");
    }
    std::printf("truth (open window): %7.3f %7.3f %7.3f %8.2f %6.3f %6.3f\n\n", truth.center.x(),
                truth.center.y(), truth.center.z(), RadToDeg(truth.yaw), truth.width, truth.height);
  }
  char json[1024];
  std::snprintf(json, sizeof json,
                "{\"success\": %s, \"mode\": \"%s\", \"seed\": %u, \"scans\": %d, \"depth_frames\": %d, "
                "\"lidar_detections\": %d, \"depth_detections\": %d, \"estimates\": %zu, "
                "\"safe_on_covered_windows\": %d, \"window_errors\": [{\"position_m\": %.4f, \"yaw_rad\": %.4f, "
                "\"width_m\": %.4f, \"height_m\": %.4f}]}",
                success ? "true" : "false", ToString(opt.mode), opt.seed, scans, frames, lidar_count, depth_count,
                estimator.estimates().size(), safe_on_covered, e_pos, e_yaw, e_w, e_h);
  if (!opt.report.empty()) {
    mkdir(opt.report.c_str(), 0755);
    std::ofstream(opt.report + "/summary.json") << json << "\n";
    std::ofstream est(opt.report + "/estimates.csv");
    for (const auto& l : csv) est << l << "\n";
    if (!est) {
      std::fprintf(stderr, "%s: cannot write %s/estimates.csv\n", argv[0], opt.report.c_str());
      return 2;
    }
    if (!opt.quiet) std::printf("report written to %s/summary.json and %s/estimates.csv\n", opt.report.c_str(), opt.report.c_str());
  }
  std::printf("%s\n", json);
  return success ? 0 : 1;
}
