-- false_safe.lua — enter_explore_exit over the first 20 generated windy and interior
-- buildings (40 runs), lidar mode, one simulator seed: the classes with the most false
-- SAFE estimates in the 1008-run campaign (docs/performance.md, "Safe estimates").
--   uavm campaign examples/campaigns/false_safe.lua -j 2 --out build/campaign-false-safe
return {
  name = "false-safe",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = {{class = "windy", seeds = {1, 20}}, {class = "interior", seeds = {1, 20}}},
  seeds = {1},
  modes = {"lidar+apriori"},
}
