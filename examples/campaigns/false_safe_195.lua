-- false_safe_195.lua — enter_explore_exit over the 195 generated buildings that had at
-- least one false SAFE estimate in the 1008-run campaign (generated_1008.lua, main before
-- the false-safe merge), lidar mode, one simulator seed: the subset for issue 11's causes
-- (docs/performance.md, "Safe estimates"). About 4.5 CPU-minutes (8.5 min on 2 busy cores).
--   uavm campaign examples/campaigns/false_safe_195.lua -j 2 --out build/campaign-fs195
local worlds = {}
local function each(class, seeds)
  for _, seed in ipairs(seeds) do worlds[#worlds + 1] = {class = class, seeds = {seed, seed}} end
end
each("windy", {
  2, 4, 7, 13, 15, 18, 20, 23, 24, 28, 30, 32, 35, 36, 37, 39, 40, 45, 49, 60, 61, 63, 65, 66,
  68, 69, 71, 73, 75, 76, 81, 83, 84})
each("interior", {
  1, 2, 8, 9, 10, 12, 13, 14, 15, 16, 17, 20, 22, 23, 24, 25, 26, 27, 28, 31, 32, 35, 37, 38,
  40, 42, 43, 45, 48, 49, 51, 54, 55, 56, 57, 58, 62, 63, 66, 69, 71, 73, 75, 76, 77, 78, 83})
each("u_shape", {
  1, 7, 14, 24, 27, 35, 37, 41, 45, 47, 49, 50, 52, 54, 56, 57, 59, 65, 70, 71, 72, 74, 77,
  79, 82, 84})
each("multi_floor", {3, 4, 8, 10, 12, 14, 16, 32, 34, 36, 37, 43, 55, 57, 81})
each("obstacle_behind", {
  23, 26, 34, 37, 38, 39, 48, 53, 54, 58, 62, 63, 64, 66, 74, 78, 80, 81, 82})
each("l_shape", {1, 3, 8, 10, 20, 26, 32, 33, 34, 35, 36, 39, 49, 50, 55, 65, 71, 74, 75, 83, 84})
each("annex", {4, 6, 30, 44, 47, 53, 63, 70, 78, 82})
each("corner", {9, 17, 33, 37, 40, 42, 63, 65, 68})
each("smoke", {7, 22, 35, 39, 46, 60, 68, 72})
each("divided", {30, 38, 51, 76})
each("simple", {32, 56})
each("no_open", {52})
return {
  name = "false-safe-195",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = worlds,
  seeds = {1},
  modes = {"lidar+apriori"},
}
