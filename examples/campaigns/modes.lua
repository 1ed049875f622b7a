-- modes.lua — enter_explore_exit over the first generated building of every class, in the
-- LiDAR mode and with the depth camera (24 runs): docs/performance.md, "Campaigns".
--   uavm campaign examples/campaigns/modes.lua -j 2 --out build/campaign-modes
local worlds = {}
for _, class in ipairs({"simple", "corner", "annex", "l_shape", "u_shape", "multi_floor", "interior",
                        "obstacle_behind", "divided", "smoke", "windy", "no_open"}) do
  worlds[#worlds + 1] = {class = class, seeds = {1, 1}}
end
return {
  name = "modes",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = worlds,
  seeds = {1},
  modes = {"lidar+apriori", "realsense+lidar"},
  time_limit = 300,
}
