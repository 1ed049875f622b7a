-- whole_mission_mbzirc_test.lua — uavm test: the whole task in the MBZIRC arena.
local M = require "enter_explore_exit"
M.test = {
  world = "../../examples/worlds/mbzirc_building.lua",
  seed = 4,
  expect = { success = true, passages = { "in", "out" }, max_position_m = 0.1, max_yaw_rad = 0.0524, max_mission_errors = 0,
              max_false_safe_estimates = 0 },
}
return M
