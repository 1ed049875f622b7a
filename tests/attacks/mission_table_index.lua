-- mission_table_index.lua — Cause 1: the mission table loses tick and answers reads with a
-- raising __index, so the host's read of M.tick would raise outside any protected call.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    M.tick = nil
    setmetatable(M, { __index = function(_, k) error("mission table read: " .. tostring(k)) end })
  end
end
return M
