local M = {}
function M.tick(ctx, cmd) error({}) end
return M
