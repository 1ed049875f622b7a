-- gc_reachable.lua — Cause 4: an engine object's __gc called by the script (a double free),
-- and on a plain table (a wild pointer).
local M = {}
local n = 0
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 and ctx.scan then
    n = n + 1
    local mt = getmetatable(ctx.scan)
    local gc = type(mt) == "table" and mt.__gc or rawget(_G, "__gc")
    if n % 2 == 1 then
      gc(ctx.scan)
    else
      gc({})
    end
  end
end
return M
