local M = {}
function M.init(ctx, params) M.speed = tonumber(params.speed) or 0.5 end
function M.tick(ctx, cmd)
  local w = ctx.windows and ctx.windows[1]
  if w then cmd:use_window(w.id) end
  cmd:lidar_mode(ctx.inside and "sensitivity" or "stability")
  cmd:line({x = ctx.pose.x + 1, y = ctx.pose.y, z = 1.5}, {speed = M.speed})
  cmd:log(string.format("t=%.2f", ctx.t))
  if ctx.t > 0.03 then cmd:set_inside(true) end
  if ctx.t > 0.05 then cmd:land() cmd:finish(true, "done") end
end
function M.state() return "flying" end
return M
