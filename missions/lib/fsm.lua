-- fsm.lua — A small state machine so that missions read like the thesis' diagrams.
--
--   local fsm = require "lib.fsm"
--   local m = fsm.new({
--     idle = { tick = function(m, ctx, cmd) if ctx.best then return "approach" end end },
--     approach = { enter = function(m, ctx, cmd) m.data.goal = ... end,
--                  tick = function(m, ctx, cmd) ... return "hover" end },
--   }, "idle")
--   m:tick(ctx, cmd)        -- runs the current state's tick; a returned name switches state
--   m:go_next(name)         -- switch at the next tick (from a request between ticks)
--   m.state, m:age(ctx)     -- current state's name, seconds spent in it
--
-- A state's tick returns nothing to stay, or the name of the next state (its enter runs
-- at once, and its tick on the next call; an enter that raised runs again at the next
-- call, before the tick). Unknown names are an error naming the state.
local fsm = {}
local Machine = {}
Machine.__index = Machine

function fsm.new(states, initial)
  assert(type(states) == "table", "fsm.new: states must be a table")
  assert(states[initial], "fsm.new: unknown initial state '" .. tostring(initial) .. "'")
  return setmetatable({ states = states, state = initial, since = nil, data = {}, history = {} }, Machine)
end

function Machine:go(name, ctx, cmd)
  local s = self.states[name]
  if not s then error("fsm: unknown state '" .. tostring(name) .. "' (from '" .. tostring(self.state) .. "')", 2) end
  local from = self.state
  self.state = name
  self.since = ctx and ctx.t or 0
  self.history[#self.history + 1] = name
  if #self.history > 64 then table.remove(self.history, 1) end
  self.entering = from or name
  if s.enter then s.enter(self, ctx, cmd, from) end
  self.entering = nil
end

function Machine:age(ctx)
  return ctx.t - (self.since or ctx.t)
end

-- A transition asked for between ticks (a request from a parent mission or the REPL):
-- taken, with its enter, at the start of the next tick.
function Machine:go_next(name)
  if not self.states[name] then error("fsm: unknown state '" .. tostring(name) .. "'", 2) end
  self.next = name
end

function Machine:tick(ctx, cmd)
  if self.since == nil then self:go(self.state, ctx, cmd) end
  -- An enter that raised (the CPU budget's error under load, say) left its state half
  -- set up: it runs again before the state's tick, not the tick on what it did not make.
  if self.entering then
    local s, from = self.states[self.state], self.entering
    if s.enter then s.enter(self, ctx, cmd, from) end
    self.entering = nil
  end
  if self.next then
    local to = self.next
    self.next = nil
    self:go(to, ctx, cmd)
  end
  local s = self.states[self.state]
  local next_state = s.tick(self, ctx, cmd)
  if next_state and next_state ~= self.state then self:go(next_state, ctx, cmd) end
  return self.state
end

return fsm
