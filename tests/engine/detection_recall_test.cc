// detection_recall_test.cc — The LiDAR window detector (Alg. 4, standalone with the
// a-priori width) measured on labelled scans (tests/support/labelled_scans.h): recall of
// open windows with both jambs visible, by category, mode and viewpoint; precision; and
// detections on covered or closed windows. Prints the table docs/algorithms.md quotes.
//
// Asserted: the targets (98 % clean, 80 % in each hard category, 99 % precision,
// no detection on a covered or closed window), met since 2026-12-25, with today's
// figures less a margin where they are higher (see docs/algorithms.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "engine/engine_pipeline.h"
#include "engine/perception/lidar_window_detector.h"
#include "tests/support/labelled_scans.h"

namespace uavm {
namespace {

using testing::GenerateLabelledScan;
using testing::LabelledScan;
using testing::OpeningState;
using testing::ScanCategory;
using testing::ScanMode;

struct Cell {
  int scans = 0, windows = 0, found = 0, detections = 0, correct = 0, on_closed = 0;
  double Recall() const { return windows ? double(found) / windows : 1.0; }
};

// A detection describes an opening when its centre is within 0.3 m of the opening's
// centre line through the wall (either face) and its width within 0.3 m.
bool Describes(const LidarWindowDetection& det, const testing::TruthOpening& o, double wall) {
  const LidarMeasurement m = det.Measurement();
  const Eigen::Vector2d c(m.cx, m.cy);
  return (c - o.centre).norm() < 0.3 + wall && std::abs(m.w - o.width) < 0.3;
}

constexpr int kPerCell = 80;  // scans per category x mode x viewpoint: 7 x 2 x 2 x 80 = 2240

std::map<std::string, Cell> Measure(Cell* all) {
  std::map<std::string, Cell> cells;
  LidarWindowDetector det;
  std::vector<LidarWindowDetection> out;
  for (int c = 0; c < testing::kScanCategories; ++c) {
    for (ScanMode mode : {ScanMode::kStability, ScanMode::kSensitivity}) {
      for (bool inside : {false, true}) {
        const auto cat = static_cast<ScanCategory>(c);
        const std::string key = std::string(ToString(cat)) + " | " + ToString(mode) + " | " +
                                (inside ? "inside" : "outside");
        Cell& cell = cells[key];
        for (int s = 1; s <= kPerCell; ++s) {
          const LabelledScan ls = GenerateLabelledScan(s, cat, mode, inside);
          if (!ls.valid) continue;
          ++cell.scans;
          if (!det.ProcessScan(ls.scan)) continue;
          // The context the engine gives the detector in flight (EnginePipeline::OnScan):
          // outside, even the sensitivity mode's "no return" is no look at empty space
          // (sunlit surfaces blind it, black is seen only to black_range).
          const LidarScanContext ctx =
              FlightScanContext(ls.uav, inside, std::nullopt, mode == ScanMode::kSensitivity, nullptr);
          out.clear();
          det.DetectStandalone({{ls.window_width, 1.4, 1.5}}, ctx, &out);
          // Where the mode cannot tell an open window from a black cover or see the facade
          // at all, no window is expected (only false detections are counted): outside in
          // the sun the sensitivity mode sees no facade; inside, looking out into open air,
          // the stability mode gets no return from an opening or a cover alike, and the
          // sensitivity mode beyond black_range neither.
          // And where "no return" is no look at empty space (ctx.black_invisible: the
          // stability mode, or any mode outside), only the returns from behind an opening
          // tell it from a black cover: a window onto a room beyond the sensor's reach is
          // a dark gap to any algorithm (a majority of its beams must show the room).
          const bool can_see = !(mode == ScanMode::kSensitivity && ls.sunlit) &&
                               !(inside && mode == ScanMode::kStability) &&
                               !(inside && ls.range > det.params().black_range);
          // Each window is counted within the envelope only (incidence up to 70 deg,
          // range up to 15 m): a neighbour of a target seen at 65 deg is often at 75-80.
          auto seen = [&](const testing::TruthOpening& o) {
            return can_see && o.edges_visible && (!ctx.black_invisible || o.seen_behind >= 0.5) &&
                   o.incidence <= DegToRad(70.0) + 1e-9 && o.range <= 15.0 + 1e-9;
          };
          for (const auto& o : ls.openings) {
            if (o.state != OpeningState::kOpen || !seen(o)) continue;
            ++cell.windows;
            bool found = false;
            for (const auto& d : out) found = found || Describes(d, o, 0.5);
            cell.found += found ? 1 : 0;
            if (!found && std::getenv("UAVM_DETECTION_MISSES"))
              std::printf("miss: %s seed %d w %.2f range %.2f inc %.1f target %d, %zu detections\n",
                          key.c_str(), s, o.width, ls.range, ls.incidence * 57.2958, o.target, out.size());
          }
          for (const auto& d : out) {
            ++cell.detections;
            bool open = false, closed = false;
            for (const auto& o : ls.openings) {
              if (!Describes(d, o, 0.5)) continue;
              (o.state == OpeningState::kOpen ? open : closed) = true;
            }
            cell.correct += open ? 1 : 0;
            cell.on_closed += (closed && !open) ? 1 : 0;
            if (!open && std::getenv("UAVM_DETECTION_MISSES"))
              std::printf("false: %s seed %d w %.2f range %.2f inc %.1f%s\n", key.c_str(), s, ls.window_width,
                          ls.range, ls.incidence * 57.2958, closed ? " (on a covered/closed window)" : "");
          }
        }
        all->scans += cell.scans;
        all->windows += cell.windows;
        all->found += cell.found;
        all->detections += cell.detections;
        all->correct += cell.correct;
        all->on_closed += cell.on_closed;
      }
    }
  }
  return cells;
}

TEST(DetectionRecall, ByCategoryModeAndViewpoint) {
  Cell all;
  const auto cells = Measure(&all);
  std::printf("| category | mode | viewpoint | scans | open windows | recall | detections | on covered/closed |\n");
  std::printf("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n");
  for (const auto& [key, c] : cells) {
    std::string k = key;
    std::printf("| %s | %d | %d | %.1f %% | %d | %d |\n", k.c_str(), c.scans, c.windows, 100.0 * c.Recall(),
                c.detections, c.on_closed);
  }
  const double precision = all.detections ? double(all.correct) / all.detections : 1.0;
  std::printf("all: %d scans, %d open windows, recall %.1f %%, %d detections, precision %.2f %%, "
              "%d on covered/closed (targets: clean 98 %%, hard categories 80 %%, precision 99 %%, 0)\n",
              all.scans, all.windows, 100.0 * all.Recall(), all.detections, 100.0 * precision, all.on_closed);
  EXPECT_GE(all.scans, 2000);
  // The targets, met since 2026-12-25 (docs/algorithms.md), and today's figures
  // less a margin: clean >= 98 % over its rows and >= 96 % in each; every hard category
  // >= 85 % (target 80 %) in each row where the mode can tell (>= 20 windows); precision
  // >= 99 %; no detection on a covered or closed window.
  Cell clean;
  for (const auto& [key, c] : cells) {
    const bool is_clean = key.rfind("clean |", 0) == 0;
    const bool hard = key.rfind("corner |", 0) == 0 || key.rfind("beside wall/pillar |", 0) == 0 ||
                      key.rfind("incidence 60-70 deg |", 0) == 0 || key.rfind("range 10-15 m |", 0) == 0;
    if (is_clean) {
      clean.windows += c.windows;
      clean.found += c.found;
      if (c.windows >= 20) {
        EXPECT_GE(c.Recall(), 0.96) << key;
      }
    }
    if (hard && c.windows >= 20) {
      EXPECT_GE(c.Recall(), 0.85) << key;
    }
  }
  EXPECT_GE(clean.Recall(), 0.98);
  EXPECT_GE(precision, 0.99);
  EXPECT_EQ(all.on_closed, 0);
  EXPECT_GE(all.Recall(), 0.95);
}

// The generator itself: deterministic, labelled as it says.
TEST(LabelledScans, DeterministicAndLabelled) {
  const LabelledScan a = GenerateLabelledScan(7, ScanCategory::kCorner, ScanMode::kStability, false);
  const LabelledScan b = GenerateLabelledScan(7, ScanCategory::kCorner, ScanMode::kStability, false);
  ASSERT_EQ(a.scan.ranges.size(), 1067u);
  EXPECT_EQ(a.scan.ranges, b.scan.ranges);
  int targets = 0;
  for (const auto& o : a.openings) targets += o.target ? 1 : 0;
  EXPECT_EQ(targets, 1);
  for (int s = 1; s <= 50; ++s) {
    const LabelledScan far = GenerateLabelledScan(s, ScanCategory::kFar, ScanMode::kStability, false);
    if (far.valid) {
      EXPECT_GE(far.range, 10.0 - 1e-9);
      EXPECT_LE(far.range, 15.0 + 1e-9);
    }
    const LabelledScan g = GenerateLabelledScan(s, ScanCategory::kGrazing, ScanMode::kStability, false);
    if (g.valid) {
      EXPECT_GE(g.incidence, 60.0 * 3.14159265 / 180 - 1e-6);
      EXPECT_LE(g.incidence, 70.0 * 3.14159265 / 180 + 1e-6);
    }
  }
  // A black cover returns nothing in the stability mode, and is seen at short range in
  // the sensitivity mode.
  int finite_stab = 0, finite_sens = 0;
  for (int s = 1; s <= 20; ++s) {
    for (ScanMode m : {ScanMode::kStability, ScanMode::kSensitivity}) {
      const LabelledScan c = GenerateLabelledScan(s, ScanCategory::kCovered, m, true);
      int n = 0;
      for (double r : c.scan.ranges) n += std::isfinite(r) ? 1 : 0;
      (m == ScanMode::kStability ? finite_stab : finite_sens) += n;
    }
  }
  EXPECT_GT(finite_sens, finite_stab);
}

}  // namespace
}  // namespace uavm
