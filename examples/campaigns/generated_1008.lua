-- generated_1008.lua — enter_explore_exit over 84 generated buildings of every class
-- (1008 runs), lidar mode, default parameters, one simulator seed, the simulator's own
-- time limit: the campaign of docs/performance.md, "Campaigns" (the 1000-mission run).
--   uavm campaign examples/campaigns/generated_1008.lua -j 2 --out build/campaign-1008
local worlds = {}
for _, class in ipairs({"simple", "corner", "annex", "l_shape", "u_shape", "multi_floor", "interior",
                        "obstacle_behind", "divided", "smoke", "windy", "no_open"}) do
  worlds[#worlds + 1] = {class = class, seeds = {1, 84}}
end
return {
  name = "generated-1008",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = worlds,
  seeds = {1},
  modes = {"lidar+apriori"},
}
