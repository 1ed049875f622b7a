-- log_bomb.lua — Cause 3: cmd:log lines of a megabyte, every tick: lines are bounded in
-- length and number, the rest dropped and counted.
local M = {}
local line = ("x"):rep(1 << 20)
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    for _ = 1, 200 do cmd:log(line) end
    if ctx.t > 3.0 then error("logged enough") end
  end
end
return M
