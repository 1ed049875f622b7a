-- shared_metatable.lua — Cause 4: the metatables the engine shares (strings, cmd) are not the
-- mission's to change.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    local smt = getmetatable("")
    smt.__index = function() while true do end end
    getmetatable(cmd).__index = nil
  end
end
return M
