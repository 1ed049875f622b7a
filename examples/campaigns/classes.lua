-- classes.lua — enter_explore_exit over 4 generated buildings of every class (48 runs),
-- lidar mode, one simulator seed: the campaign of docs/performance.md, "Campaigns".
--   uavm campaign examples/campaigns/classes.lua -j 2 --out build/campaign-classes
local worlds = {}
for _, class in ipairs({"simple", "corner", "annex", "l_shape", "u_shape", "multi_floor", "interior",
                        "obstacle_behind", "divided", "smoke", "windy", "no_open"}) do
  worlds[#worlds + 1] = {class = class, seeds = {1, 4}}
end
return {
  name = "classes",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = worlds,
  seeds = {1},
  modes = {"lidar+apriori"},
  time_limit = 300,
}
