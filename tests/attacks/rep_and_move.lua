-- rep_and_move.lua — Cause 2: long C calls that allocate nothing: string.rep of an empty
-- string 2^62 times, table.move over 2^50 empty slots.
local M = {}
local n = 0
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    n = n + 1
    if n % 2 == 1 then
      string.rep("", 1 << 62)
    else
      table.move({}, 1, 1 << 50, 2)
    end
  end
end
return M
