-- memory_bomb.lua — A mission that grows without bound after 2 s: the memory cap must stop
-- it, the state must recover, and the engine keeps ticking.
local M = {}
local hoard = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 2.0 then
    local t = {}
    for i = 1, 1e9 do t[i] = { i, i, i } end
    hoard[#hoard + 1] = t
  end
end
return M
