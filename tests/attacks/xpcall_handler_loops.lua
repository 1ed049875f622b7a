-- xpcall_handler_loops.lua — Cause 2: the budget's error lands in a message handler that
-- never returns (message handlers run with hooks off).
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    xpcall(function() while true do end end, function() while true do end end)
  end
end
return M
