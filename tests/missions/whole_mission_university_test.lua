-- whole_mission_university_test.lua — uavm test: in through a first-floor window of the
-- small university building, round its 4 x 4 m room at 1 m from the walls, out, home.
local M = require "enter_explore_exit"
M.test = {
  world = "../../examples/worlds/university_building.lua",
  seed = 5,
  params = { d_des = 1.0, d_off = 0.4, search_z = 3.7 },
  expect = { success = true, passages = { "in", "out" }, max_position_m = 0.1, max_yaw_rad = 0.0524,
              max_false_safe_estimates = 0 },
}
return M
