-- enter_raises_once.lua — A state whose enter raises the first time (as the CPU budget's
-- error does under load): lib/fsm runs the enter again at the next tick, before the
-- state's tick, so the tick never sees a state its enter did not finish setting up.
local fsm = require "lib.fsm"
local M = {}
local machine
local enters = 0

local states = {
  start = { tick = function(m, ctx, cmd)
    cmd:hover()
    if ctx.t > 1.0 then return "set_up" end
  end },
  set_up = {
    enter = function(m, ctx, cmd)
      enters = enters + 1
      if enters == 1 then error("raised half-way through the enter") end
      m.data.ready = true
    end,
    tick = function(m, ctx, cmd)
      cmd:hover()
      if not m.data.ready then cmd:finish(false, "the tick ran on a state its enter did not finish"); return end
      cmd:finish(enters == 2, string.format("set up after %d enters", enters))
    end,
  },
}

function M.init(ctx) machine = fsm.new(states, "start") end
function M.tick(ctx, cmd) machine:tick(ctx, cmd) end
return M
