return { tick = function(ctx, cmd) cmd:hover() end }
