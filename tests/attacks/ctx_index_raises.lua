-- ctx_index_raises.lua — Cause 1: ctx given a metatable whose __index/__newindex raise, so
-- that the host's own updates of ctx would run them outside the protected call.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 and not getmetatable(ctx) then
    ctx.pose, ctx.best, ctx.windows = nil, nil, nil
    setmetatable(ctx, { __index = function() error("ctx read by the host") end,
                        __newindex = function() error("ctx written by the host") end })
  end
end
return M
