-- no_opening_cuts.lua — an engine configuration for a test (issue 11): returns inside an
-- opening no longer cut it (depth_front = depth_behind = 0), so a divided window is one
-- SAFE estimate centred on its mullion. What is left to stop the flythrough is its own
-- corridor check (missions/flythrough.lua, uavm.corridor_clear).
return { pipeline = { opening = { depth_front = 0, depth_behind = 0 } } }
