-- pcall_runaway.lua — Cause 2: a runaway loop inside pcall inside a loop: the budget's error
-- is swallowed by the mission's own pcall, over and over.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    while true do
      pcall(function() while true do end end)
    end
  end
end
return M
