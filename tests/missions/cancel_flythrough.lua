-- cancel_flythrough.lua — Cancel semantics of the flythrough (thesis 4.1.1), driven like a
-- parent mission: find the window, request the flythrough, then cancel it in the state
-- given by --param cancel_in=STATE. Expected: approaching / hover / fly_through -> idle;
-- flythrough in progress before the window -> escaping -> back to the hover point.
-- The mission finishes with success only when the machine did what the thesis says.
local flythrough = require "flythrough"
local params = require "lib.params"

local M = {}
M.params = { cancel_in = "in_progress", x = -2.5, y = -12.0, z = 2.2, heading = 1.5708 }
local P, phase, mark = nil, "search", 0

function M.init(ctx, given)
  P = params.merge(M.params, given, "cancel_flythrough")
  flythrough.init(ctx, { autostart = false, finish = false, hover_time = 1.0 })
end

function M.tick(ctx, cmd)
  if phase == "search" then
    if ctx.best and ctx.best.safe then
      flythrough.request("fly_through", ctx.best.id)
      phase = "flying"
    else
      cmd:line({ x = P.x, y = P.y, z = P.z }, { speed = 1.0, heading = P.heading })
    end
    return
  end
  flythrough.tick(ctx, cmd)
  local s = flythrough.state()
  if phase == "flying" and s == P.cancel_in then
    cmd:log("cancel in " .. s)
    flythrough.request("cancel")
    phase = "cancelled"
    mark = #flythrough.history()
    return
  end
  if phase == "cancelled" then
    local escaped = false
    local h = flythrough.history()
    for i = mark + 1, #h do escaped = escaped or h[i] == "escaping" end
    if P.cancel_in == "in_progress" then
      -- Not yet through: escape, then hover in front again, and not pass.
      if s == "hover" and escaped then
        if flythrough.last_passed() then cmd:finish(false, "passed the window after cancel") end
        cmd:finish(true, "cancel in progress: escaped back to the hover point")
      end
    elseif s == "idle" then
      cmd:finish(true, "cancel in " .. P.cancel_in .. ": stopped, idle")
    elseif s ~= P.cancel_in then
      cmd:finish(false, "cancel in " .. P.cancel_in .. " went to " .. s)
    end
  end
  if ctx.t > 120 then cmd:finish(false, "no cancel outcome in 120 s (last state " .. s .. ")") end
end

return M
