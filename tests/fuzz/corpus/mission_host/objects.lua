local s = uavm.Scan{ranges = {1, 2, 3}, angle_min = 0, angle_increment = 0.1}
return { tick = function(ctx, cmd) local mt = getmetatable(ctx.scan) pcall(setmetatable, ctx, {__index = error}) cmd:hover() end }
