-- small.lua — The campaign of the tests (tests/campaign/): 4 generated buildings, 1 seed,
-- lidar mode, a short time limit. Paths are relative to this file's directory first.
return {
  name = "small",
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = {
    {class = "simple", seeds = {1, 2}},
    {class = "corner", seeds = {1, 2}},
  },
  seeds = {1},
  modes = {"lidar+apriori"},
  time_limit = 120,
}
