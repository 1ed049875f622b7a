// logged_map_test.cc — The exploration's map read back from the mission log, and drawn in
// the report's map (branch explored-area, issue 12: "the map in the report").
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/report/logged_map.h"
#include "drivers/report/report_writer.h"

namespace uavm::report {
namespace {

Event Log(double t, const std::string& text) { return Event{t, "log", text, Eigen::Vector3d::Zero()}; }

// A 5 x 5 cell map (0.1 m) as missions/explore.lua logs it: two lines of two characters
// (the odd last column and southmost row are not logged).
std::vector<Event> Logged() {
  return {Log(1.0, "[    1.00] exploring"),
          Log(2.0, "[    2.00] map: 5 x 5 cells of 0.10 m from (-1.00, 2.00), 2 cells a character, north up"),
          Log(2.0, "[    2.00] map| #."),
          Log(2.0, "[    2.00] map|  ")};
}

TEST(LoggedMap, ReadsTheLastCompleteMapOfTheLog) {
  LoggedMap m = LoggedMapFromEvents(Logged());
  ASSERT_EQ(m.width, 2);
  ASSERT_EQ(m.height, 2);
  EXPECT_DOUBLE_EQ(m.cell, 0.2);
  EXPECT_DOUBLE_EQ(m.x0, -1.0);
  EXPECT_DOUBLE_EQ(m.y0, 2.1);  // the southmost cell row is not in the log
  EXPECT_EQ(m.rows[0], "#.");
  EXPECT_EQ(m.rows[1], "  ");
  EXPECT_DOUBLE_EQ(m.t, 2.0);
  // A second map that the log cut short does not replace the first.
  std::vector<Event> e = Logged();
  e.push_back(Log(3.0, "map: 9 x 9 cells of 0.10 m from (0.00, 0.00), 2 cells a character, north up"));
  e.push_back(Log(3.0, "map| ...."));
  e.push_back(Log(3.0, "returning"));
  m = LoggedMapFromEvents(e);
  EXPECT_EQ(m.width, 2);
  EXPECT_DOUBLE_EQ(m.t, 2.0);
  // No map, no layer.
  EXPECT_EQ(LoggedMapFromEvents({Log(1.0, "map| ##")}).width, 0);
}

std::string Read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(LoggedMap, TheReportDrawsItUnderTheTruthWithALegendEntry) {
  FlightRecord r;
  r.title = "t";
  r.events = Logged();
  r.exploration_map = LoggedMapFromEvents(r.events);
  PathSample p;
  p.truth = Eigen::Vector3d(-1, 2, 1);
  r.path.push_back(p);
  p.truth = Eigen::Vector3d(0, 3, 1);
  r.path.push_back(p);
  char dir[] = "/tmp/uavm_logged_map_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  std::string error;
  ASSERT_TRUE(WriteReport(r, dir, &error)) << error;
  const std::string svg = Read(std::string(dir) + "/map.svg");
  EXPECT_NE(svg.find("class=\"exploration-map\""), std::string::npos);
  EXPECT_NE(svg.find("map: free"), std::string::npos);
  EXPECT_NE(svg.find("map: occupied"), std::string::npos);
  // Without a logged map there is no layer and no legend entry.
  r.exploration_map = LoggedMap{};
  ASSERT_TRUE(WriteReport(r, dir, &error)) << error;
  EXPECT_EQ(Read(std::string(dir) + "/map.svg").find("exploration-map"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace uavm::report
