-- smoke_84.lua — enter_explore_exit over the 84 generated smoke buildings (smoke inside
-- and/or outside), lidar mode, default parameters, one simulator seed.
--   uavm campaign examples/campaigns/smoke_84.lua -j 2 --out build/campaign-smoke
return {
  name = "smoke-84",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = { { class = "smoke", seeds = {1, 84} } },
  seeds = {1},
  modes = {"lidar+apriori"},
}
