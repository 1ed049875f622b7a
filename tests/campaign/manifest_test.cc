// manifest_test.cc — Campaign manifests (strict), their runs and keys, shards, Wilson intervals.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "programs/campaign/batch_scripts.h"
#include "programs/campaign/campaign_report.h"
#include "programs/campaign/manifest.h"
#include "programs/campaign/results.h"

namespace uavm::programs::campaign {
namespace {

Manifest Parse(const std::string& lua) { return LoadManifestString(lua, "m.lua"); }

std::string ErrorOf(const std::string& lua) {
  try {
    Parse(lua);
  } catch (const ManifestError& e) {
    return e.what();
  }
  return "";
}

TEST(Manifest, ExpandsEveryCombinationInOrderWithStableKeys) {
  const Manifest m = Parse(R"(return {
    missions = {"a.lua", "b.lua"},
    worlds = {"w.lua", {class = "corner", seeds = {3, 5}}},
    seeds = {1, 2}, modes = {"lidar+apriori", "realsense+lidar"},
    params = {{}, {speed = 1.5, tag = "x", fast = true}},
  })");
  const std::vector<campaign::Run> runs = ExpandRuns(m);
  ASSERT_EQ(runs.size(), 2u * 4u * 2u * 2u * 2u);
  EXPECT_EQ(runs[0].key, "a.lua|w.lua|seed=1|lidar+apriori|default");
  EXPECT_EQ(runs[1].key, "a.lua|w.lua|seed=1|lidar+apriori|fast=true,speed=1.5,tag=x");
  EXPECT_EQ(runs[8].key, "a.lua|gen:corner:3|seed=1|lidar+apriori|default");
  EXPECT_EQ(runs[8].world_class, "corner");
  EXPECT_EQ(*runs[8].world_seed, 3u);
  EXPECT_EQ(runs[0].world_class, "file:w");
  std::set<std::string> keys, ids;
  for (const campaign::Run& r : runs) {
    keys.insert(r.key);
    ids.insert(r.id);
    EXPECT_EQ(r.id, HashId(r.key));
    EXPECT_EQ(r.id.size(), 16u);
  }
  EXPECT_EQ(keys.size(), runs.size());
  EXPECT_EQ(ids.size(), runs.size());
  // The same manifest gives the same runs.
  const std::vector<campaign::Run> again = ExpandRuns(m);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(again[i].key, runs[i].key);
}

TEST(Manifest, DefaultsOneSeedLidarModeAndTheMissionsParameters) {
  const Manifest m = Parse(R"(return {missions = "a.lua", worlds = {"w.lua"}})");
  const std::vector<campaign::Run> runs = ExpandRuns(m);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].key, "a.lua|w.lua|seed=1|lidar+apriori|default");
  EXPECT_EQ(m.name, "m");
}

TEST(Manifest, RefusesWhatItDoesNotKnowNamingThePath) {
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {"w"}, seed = {1}})").find("m.lua: seed: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {{class = "corner", seed = {1, 2}}}})")
                .find("worlds[1].seed: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {{class = "nope", seeds = {1, 2}}}})")
                .find("worlds[1].class: unknown world class 'nope'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {{class = "corner", seeds = {5, 2}}}})")
                .find("worlds[1].seeds: expected first <= last"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {{class = "corner", seeds = {1, 2, 3}}}})")
                .find("worlds[1].seeds: expected {first, last}"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {"w"}, modes = {"lidar"}})").find("modes[1]: expected"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {}, worlds = {"w"}})").find("missions: expected a list of mission files, got an empty list"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {worlds = {"w"}})").find("missions: missing"), std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {"w", "w"}})").find("listed twice"), std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {"w"}, time_limit = -1})").find("time_limit: expected"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(return {missions = {"a"}, worlds = {"w"}, params = {{x = {}}}})").find("params[1].x: expected"),
            std::string::npos);
  EXPECT_NE(ErrorOf("return {missions = {'a'}, worlds = {'w'}, os.exit()}").find("m.lua:1:"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"(return {missions = {"a"}, worlds = {"w"}})"), "");
}

TEST(Manifest, ShardsPartitionTheRuns) {
  const Manifest m = Parse(R"(return {missions = {"a"}, worlds = {{class = "simple", seeds = {1, 10}}}})");
  const std::vector<campaign::Run> runs = ExpandRuns(m);
  std::set<std::string> seen;
  for (int i = 0; i < 3; ++i)
    for (const campaign::Run& r : SelectShard(runs, i, 3)) EXPECT_TRUE(seen.insert(r.key).second) << r.key;
  EXPECT_EQ(seen.size(), runs.size());
  int index = 0, count = 0;
  std::string error;
  EXPECT_TRUE(ParseShard("2/3", &index, &count, &error));
  EXPECT_EQ(index, 2);
  EXPECT_EQ(count, 3);
  EXPECT_FALSE(ParseShard("3/3", &index, &count, &error));
  EXPECT_FALSE(ParseShard("1/0", &index, &count, &error));
  EXPECT_FALSE(ParseShard("1/3x", &index, &count, &error));
}

TEST(CampaignReport, WilsonIntervals) {
  // Reference values: Wilson score interval, z = 1.96.
  const Interval a = Wilson(1, 4);
  EXPECT_NEAR(a.rate, 0.25, 1e-12);
  EXPECT_NEAR(a.low, 0.0456, 1e-4);
  EXPECT_NEAR(a.high, 0.6994, 1e-4);
  const Interval none = Wilson(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 1e-4);
  const Interval all = Wilson(50, 50);
  EXPECT_NEAR(all.low, 0.9287, 1e-4);
  EXPECT_EQ(all.high, 1.0);
  const Interval empty = Wilson(0, 0);
  EXPECT_EQ(empty.rate, 0.0);
}

TEST(Results, FromASummaryLineAndCanonicalWithoutTiming) {
  const Manifest m = Parse(R"(return {missions = {"a"}, worlds = {{class = "simple", seeds = {1, 1}}}})");
  const campaign::Run run = ExpandRuns(m)[0];
  const Json r = MakeResult(run, 0,
                            "uavm sim: ...\n{\"success\": true, \"collisions\": 0, \"wall_time_s\": 0.5, "
                            "\"passages\": [{}, {}], \"message\": \"done\"}\n",
                            "");
  EXPECT_TRUE(r["success"].get<bool>());
  EXPECT_TRUE(r["flown"].get<bool>());
  EXPECT_EQ(r["passages"], 2);
  EXPECT_EQ(r["timing"]["wall_time_s"], 0.5);
  Json other = r;
  other["timing"]["wall_time_s"] = 9.0;
  EXPECT_EQ(CanonicalLine(r), CanonicalLine(other));
  other["success"] = false;
  EXPECT_NE(CanonicalLine(r), CanonicalLine(other));
  const Json bad = MakeResult(run, 2, "", "[Engine]: x\nuavm sim: w.lua: walls[1]: bad\n");
  EXPECT_FALSE(bad["flown"].get<bool>());
  EXPECT_FALSE(bad["success"].get<bool>());
  EXPECT_EQ(bad["error"], "uavm sim: w.lua: walls[1]: bad");
}

TEST(BatchScripts, ParallelLinesAndSlurmArray) {
  BatchOptions o;
  o.uavm = "/bin/uavm";
  o.manifest = "/m/it's.lua";
  o.out_dir = "/shared/c";
  o.shards = 3;
  const std::string tasks = ParallelTasks(o);
  EXPECT_NE(tasks.find("'/bin/uavm' campaign '/m/it'\\''s.lua' --shard 2/3 --out '/shared/c/shard-2'"), std::string::npos);
  EXPECT_EQ(std::count(tasks.begin(), tasks.end(), '\n'), 3);
  const std::string sbatch = SlurmScript(o);
  EXPECT_NE(sbatch.find("#SBATCH --array=0-2\n"), std::string::npos);
  EXPECT_NE(sbatch.find("--shard \"$SLURM_ARRAY_TASK_ID/3\""), std::string::npos);
}


// explored-area: the rooms' explored fractions from the summary into the result, and
// their mean over the rooms (not over the runs) into the group's figures.
TEST(Results, ExploredFractionsOfTheRoomsAndTheirMeanPerGroup) {
  const Manifest m = Parse(R"(return {missions = {"a"}, worlds = {{class = "simple", seeds = {1, 2}}}})");
  const std::vector<campaign::Run> runs = ExpandRuns(m);
  const Json a = MakeResult(runs[0], 0,
                            "{\"success\": true, \"explored\": {\"rooms\": [{\"fraction\": 1.0}, {\"fraction\": 0.5}], "
                            "\"mean_fraction\": 0.75}}\n",
                            "");
  EXPECT_EQ(a["explored_fraction"], 0.75);
  EXPECT_EQ(a["explored_rooms"], 2);
  ASSERT_TRUE(a["explored_fractions"].is_array());
  EXPECT_EQ(a["explored_fractions"][1], 0.5);
  const Json b = MakeResult(runs[1], 0, "{\"success\": true, \"explored\": {\"rooms\": [{\"fraction\": 0.9}], "
                                        "\"mean_fraction\": 0.9}}\n", "");
  const Json none = MakeResult(runs[1], 0, "{\"success\": true, \"explored\": null}\n", "");
  EXPECT_TRUE(none["explored_fraction"].is_null());
  EXPECT_TRUE(none["explored_rooms"].is_null());
  const Json s = CampaignSummary({a, b, none}, "t");
  EXPECT_EQ(s["overall"]["explored_rooms"], 3);
  EXPECT_EQ(s["overall"]["explored_runs"], 2);
  EXPECT_NEAR(s["overall"]["explored_fraction_mean"].get<double>(), (1.0 + 0.5 + 0.9) / 3, 1e-6);
  EXPECT_EQ(s["overall"]["explored_rooms_below_95"], 2);
}

}  // namespace
}  // namespace uavm::programs::campaign
