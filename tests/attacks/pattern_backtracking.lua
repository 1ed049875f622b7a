-- pattern_backtracking.lua — Cause 2: one long C call, a pattern that backtracks
-- quadratically over a 60 000-byte subject (no Lua instruction runs to stop it).
local M = {}
local subject = ("a"):rep(60000)
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    string.find(subject, ".-b")
  end
end
return M
