-- whole_mission_hut_test.lua — uavm test: the whole task at the desert hut (thesis 6.5).
-- The hut's 2 m entrance leaves 0.25 m of wall either side: Alg. 4 needs one edge to end
-- a wall segment of l_min = 8 beams, which those are only from nearer than ~3.3 m, so the
-- facade is searched from 3 m. Inside, 2.5 m across, the room is explored by a turn in place.
local M = require "enter_explore_exit"
M.test = {
  world = "../../examples/worlds/desert_hut.lua",
  seed = 3,
  params = { d_search = 3.0, search_z = 1.0 },
  expect = { success = true, passages = { "in", "out" }, max_position_m = 0.1, max_yaw_rad = 0.0524, max_mission_errors = 0,
              max_false_safe_estimates = 0 },
}
return M
