return { tick = function(ctx, cmd) local t = {} while true do t[#t+1] = ('x'):rep(100) end end }
