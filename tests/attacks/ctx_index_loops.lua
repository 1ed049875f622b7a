-- ctx_index_loops.lua — Cause 1: ctx given an __index that never returns: the host's update
-- of ctx must not run it (raw access) or must stop it (budget).
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 and not getmetatable(ctx) then
    ctx.pose, ctx.velocity, ctx.windows = nil, nil, nil
    setmetatable(ctx, { __index = function() while true do end end, __newindex = function() while true do end end })
  end
end
return M
