-- endless_loop.lua — A mission that never returns from tick after 2 s: the CPU budget must
-- stop it within the tick, and the engine keeps ticking.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 2.0 then
    while true do end
  end
end
return M
