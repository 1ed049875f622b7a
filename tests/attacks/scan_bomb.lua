-- scan_bomb.lua — Cause 3: uavm.Scan objects hold their beams outside the Lua heap; kept,
-- they must count against the mission's memory cap.
local M = {}
local hoard = {}
local ranges = {}
for i = 1, 2000 do ranges[i] = 5.0 end
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    for _ = 1, 1e9 do
      hoard[#hoard + 1] = uavm.Scan{ ranges = ranges, angle_min = 0, angle_increment = 0.001 }
    end
  end
end
return M
