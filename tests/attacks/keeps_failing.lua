-- keeps_failing.lua — The design's last resort: a mission that fails every tick from 1 s on
-- is abandoned after 250 failed ticks in a row; the engine keeps hovering and reporting.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then error("broken for good") end
end
return M
