-- sort_hostile.lua — Cause 2: table.sort with a comparator that swallows the budget's error
-- in pcall and never decides.
local M = {}
local t = {}
for i = 1, 2000 do t[i] = i end
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    table.sort(t, function(a, b)
      pcall(function() while true do end end)
      return a < b
    end)
  end
end
return M
