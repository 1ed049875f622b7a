// world_loader_test.cc — The example worlds load; every kind of mistake is refused by name.
#include "drivers/sim/world_loader.h"

#include <gtest/gtest.h>

#include "drivers/sim/world.h"

namespace uavm::sim {
namespace {

std::string Examples() { return std::string(UAVM_SOURCE_DIR) + "/examples/worlds/"; }

int Count(const CompiledWorld& c, OpeningState s) {
  int n = 0;
  for (const auto& w : c.windows) n += w.state == s;
  return n;
}

TEST(WorldLoader, ExampleWorldsLoad) {
  const World mbzirc = LoadWorldFile(Examples() + "mbzirc_building.lua");
  const CompiledWorld m = Compile(mbzirc);
  EXPECT_EQ(m.windows.size(), 36u);
  EXPECT_EQ(Count(m, OpeningState::kOpen), 3);  // one per floor
  EXPECT_EQ(Count(m, OpeningState::kCovered), 33);
  EXPECT_EQ(mbzirc.smoke.size(), 1u);
  EXPECT_EQ(mbzirc.apriori.size(), 3u);
  EXPECT_TRUE(mbzirc.sun);

  const World uni = LoadWorldFile(Examples() + "university_building.lua");
  const CompiledWorld u = Compile(uni);
  EXPECT_EQ(u.windows.size(), 8u);
  EXPECT_EQ(Count(u, OpeningState::kOpen), 3);
  for (const auto& w : u.windows) {
    EXPECT_DOUBLE_EQ(w.geometry.width, 1.85);
    EXPECT_DOUBLE_EQ(w.geometry.height, 1.0);
  }

  const World hut = LoadWorldFile(Examples() + "desert_hut.lua");
  const CompiledWorld h = Compile(hut);
  ASSERT_EQ(h.windows.size(), 1u);
  EXPECT_EQ(h.windows[0].name, "entrance");
  EXPECT_NEAR(h.windows[0].geometry.center.z(), 1.0, 1e-12);
  // The entrance's normal points into the hut (+y).
  EXPECT_NEAR(h.windows[0].geometry.yaw, M_PI / 2, 1e-12);
}

TEST(WorldLoader, OpeningsAreCutThroughTheWall) {
  const World w = LoadWorldString(R"(return {
    walls = { { center = {0, 0, 2}, size = {10, 0.2, 4},
                openings = { { offset = -2, z = 1.5, width = 2, height = 1 },
                             { offset = -2, z = 3.25, width = 2, height = 0.5, state = "covered" },
                             { offset = 3, z = 2, width = 1, height = 2, state = "closed" } } } },
    start = { position = {0, -5, 1} } })",
                                    "cut.lua");
  const CompiledWorld c = Compile(w);
  double solid_area = 0.0;
  int covers = 0;
  for (const Box& b : c.solids) {
    if (b.size.y() < 0.1) {
      ++covers;
      continue;
    }
    solid_area += b.size.x() * b.size.z();
  }
  EXPECT_NEAR(solid_area, 40.0 - 2.0 - 1.0 - 2.0, 1e-9);  // wall minus openings
  EXPECT_EQ(covers, 2);
}

struct Bad {
  const char* name;
  const char* source;
  const char* expected;  // part of the message
};

TEST(WorldLoader, MistakesAreRefusedNamingThePlace) {
  const std::string start = "start = { position = {0, -5, 1} }";
  const std::vector<Bad> cases = {
      {"unknown top-level key", "return { walls = {}, windows = {}, start = { position = {0,0,1} } }",
       "bad.lua: windows: unknown key"},
      {"misspelt nested key", "return { walls = { { center = {0,0,1}, size = {1,1,1}, yaww = 1 } }, start = { position = {0,0,1} } }",
       "walls[1].yaww: unknown key"},
      {"wrong type", "return { walls = { { center = {0,0,1}, size = 3 } }, start = { position = {0,0,1} } }",
       "walls[1].size: expected a list of three numbers"},
      {"negative size", "return { walls = { { center = {0,0,1}, size = {1,-1,1} } }, start = { position = {0,0,1} } }",
       "walls[1].size[2]: expected a number in (0, 1000] m, got -1"},
      {"bad enum", "return { obstacles = { { center = {0,0,1}, size = {1,1,1}, surface = \"glossy\" } }, start = { position = {0,0,1} } }",
       "obstacles[1].surface: expected one of 'white', 'dark', 'black', got 'glossy'"},
      {"bad opening state",
       "return { walls = { { center = {0,0,2}, size = {4,0.2,4}, openings = { { z = 2, width = 1, height = 1, state = \"ajar\" } } } }, start = { position = {0,-3,1} } }",
       "walls[1].openings[1].state: expected one of"},
      {"opening past the wall end",
       "return { walls = { { center = {0,0,2}, size = {4,0.2,4}, openings = { { offset = 1.8, z = 2, width = 1, height = 1 } } } }, start = { position = {0,-3,1} } }",
       "walls[1].openings[1]: the opening (offset 1.8, width 1) runs past the wall's ends"},
      {"opening above the wall",
       "return { walls = { { center = {0,0,2}, size = {4,0.2,4}, openings = { { z = 3.8, width = 1, height = 1 } } } }, start = { position = {0,-3,1} } }",
       "runs past the wall's bottom"},
      {"overlapping openings",
       "return { walls = { { center = {0,0,2}, size = {8,0.2,4}, openings = { { offset = 0, z = 2, width = 2, height = 1 }, { offset = 1, z = 2.5, width = 2, height = 1 } } } }, start = { position = {0,-3,1} } }",
       "walls[1].openings[2]: overlaps openings[1]"},
      {"missing start", "return { walls = {} }", "start: missing"},
      {"missing field", "return { apriori_windows = { { width = 2, height = 2 } }, start = { position = {0,0,1} } }",
       "apriori_windows[1].altitude: missing"},
      {"list with a name", "return { walls = { main = { center = {0,0,1}, size = {1,1,1} } }, start = { position = {0,0,1} } }",
       "walls: expected a list; found the key 'main'"},
      {"four numbers", "return { start = { position = {0, 0, 1, 4} } }", "start.position: expected a list of three numbers"},
      {"start below ground", "return { start = { position = {0, 0, -1} } }", "start.position: below the ground"},
      {"negative smoke", "return { smoke = { { center = {0,0,1}, size = {1,1,1}, density = -2 } }, start = { position = {0,0,1} } }",
       "smoke[1].density: expected a number in [0, 1000] (extinction per metre)"},
      {"not a table", "return 42", "bad.lua: the world file must return a table, it returned 42"},
      {"syntax error", "return { walls = { }\n, start = = 3 }", "bad.lua:2:"},
      {"runtime error", "local x = nil\nreturn { walls = x.y }", "bad.lua:2:"},
      {"endless loop", "while true do end", "ran too long"},
      {"no file access", "return { name = io.read() }", "bad.lua:1:"},
      {"unknown wind key", "return { wind = { mean = {1, 0}, gusts = 1 }, start = { position = {0,0,1} } }",
       "bad.lua: wind.gusts: unknown key (known here: correlation_time, gust_sigma, mean)"},
      {"wind mean of three", "return { wind = { mean = {1, 0, 0} }, start = { position = {0,0,1} } }",
       "wind.mean: expected a list of two numbers {x, y}"},
      {"wind mean not a number", "return { wind = { mean = {1, 'x'} }, start = { position = {0,0,1} } }",
       "wind.mean[2]: expected a number, got 'x'"},
      {"wind too strong", "return { wind = { mean = {4, 4} }, start = { position = {0,0,1} } }",
       "wind.mean: expected a disturbance of at most 5 m/s^2"},
      {"negative gusts", "return { wind = { gust_sigma = -1 }, start = { position = {0,0,1} } }",
       "wind.gust_sigma: expected a number in [0, 5] (m/s^2), got -1"},
      {"zero correlation", "return { wind = { correlation_time = 0 }, start = { position = {0,0,1} } }",
       "wind.correlation_time: expected a number in (0, 600] (s), got 0"},
      {"wind not a table", "return { wind = 3, start = { position = {0,0,1} } }", "wind: expected a table, got 3"},
      {"unknown localisation key", "return { localisation = { sigma = 1 }, start = { position = {0,0,1} } }",
       "localisation.sigma: unknown key (known here: correlation_time, sigma_inside, sigma_outside, sigma_yaw)"},
      {"localisation out of range", "return { localisation = { sigma_outside = 11 }, start = { position = {0,0,1} } }",
       "localisation.sigma_outside: expected a number in [0, 10] (m), got 11"},
      {"yaw noise out of range", "return { localisation = { sigma_yaw = 1 }, start = { position = {0,0,1} } }",
       "localisation.sigma_yaw: expected a number in [0, 0.5] (rad), got 1"},
      {"localisation wrong type", "return { localisation = { sigma_inside = true }, start = { position = {0,0,1} } }",
       "localisation.sigma_inside: expected a number, got true"},
  };
  for (const Bad& b : cases) {
    try {
      LoadWorldString(b.source, "bad.lua");
      ADD_FAILURE() << b.name << ": accepted";
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(b.expected), std::string::npos)
          << b.name << ": message was\n  " << e.what() << "\nexpected to contain\n  " << b.expected;
    }
  }
}

TEST(WorldLoader, WindAndLocalisationAreOptionalWithDefaults) {
  const World none = LoadWorldString("return { start = { position = {0, 0, 1} } }", "none.lua");
  EXPECT_FALSE(none.wind.has_value());
  EXPECT_FALSE(none.localisation.has_value());
  const World w = LoadWorldString(R"(return {
    wind = { mean = {0.5, -0.25}, gust_sigma = 0.3, correlation_time = 4 },
    localisation = { sigma_outside = 0.4, sigma_inside = 0.05, correlation_time = 30, sigma_yaw = 0.01 },
    start = { position = {0, 0, 1} } })",
                                  "windy.lua");
  ASSERT_TRUE(w.wind && w.localisation);
  EXPECT_EQ(w.wind->mean, Eigen::Vector2d(0.5, -0.25));
  EXPECT_DOUBLE_EQ(w.wind->gust_sigma, 0.3);
  EXPECT_DOUBLE_EQ(w.wind->correlation_time, 4.0);
  EXPECT_DOUBLE_EQ(w.localisation->sigma_outside, 0.4);
  EXPECT_DOUBLE_EQ(w.localisation->sigma_inside, 0.05);
  EXPECT_DOUBLE_EQ(w.localisation->correlation_time, 30.0);
  EXPECT_DOUBLE_EQ(w.localisation->sigma_yaw, 0.01);
  // Keys left out keep the defaults (the simulator's own: simulator.h).
  const World partial = LoadWorldString("return { wind = { gust_sigma = 1 }, localisation = {}, start = { position = {0, 0, 1} } }",
                                        "partial.lua");
  ASSERT_TRUE(partial.wind && partial.localisation);
  EXPECT_EQ(partial.wind->mean, Eigen::Vector2d::Zero());
  EXPECT_DOUBLE_EQ(partial.wind->correlation_time, WindSpec{}.correlation_time);
  EXPECT_DOUBLE_EQ(partial.localisation->sigma_outside, LocalisationSpec{}.sigma_outside);
  EXPECT_DOUBLE_EQ(partial.localisation->sigma_yaw, LocalisationSpec{}.sigma_yaw);
}

TEST(WorldLoader, MissingFileIsNamed) {
  try {
    LoadWorldFile("/nonexistent/world.lua");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.lua"), std::string::npos) << e.what();
  }
}

TEST(World, ApertureDistanceIgnoresTheWallThickness) {
  WorldWindow w;
  w.geometry.center = {0, 0, 2};
  w.geometry.yaw = 0.0;  // normal +x
  w.thickness = 0.3;
  EXPECT_NEAR(ApertureDistance(w, {0.15, 0, 2}), 0.0, 1e-12);   // on the face
  EXPECT_NEAR(ApertureDistance(w, {-0.25, 0, 2}), 0.1, 1e-12);  // 10 cm off the face
  EXPECT_NEAR(ApertureDistance(w, {0.0, 0.03, 2.04}), 0.05, 1e-12);
}

}  // namespace
}  // namespace uavm::sim
