-- estimator_size.lua — Cause 3: an engine object asked for an absurd size.
local M = {}
function M.tick(ctx, cmd)
  cmd:hover()
  if ctx.t > 1.0 then
    uavm.WindowEstimator{ max_queued = 2^31 - 1 }
  end
end
return M
