-- gc_finalizer_loops.lua — Cause 2: a __gc finalizer that never returns (finalizers run with
-- hooks off, also at lua_close).
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    setmetatable({}, { __gc = function() while true do end end })
    collectgarbage()
  end
end
return M
