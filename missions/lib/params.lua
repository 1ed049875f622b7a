-- params.lua — Mission parameters: defaults, overridden by what the caller gives, checked.
--
--   local P = params.merge(M.params, given, "wall_follow")
--
-- An unknown name or a value of another type than the default is an error naming the
-- mission and the parameter (a misspelt parameter must not be silently ignored).
-- Afterwards the table given as `defaults` (M.params) holds the values in use, so that
-- `mission.params` at the REPL prompt shows what flies; the defaults themselves are kept
-- aside, and a later merge (a new init) starts from them again.
local params = {}

local originals = setmetatable({}, { __mode = "k" })  -- M.params -> a copy of its defaults

function params.merge(shown, given, mission)
  local defaults = originals[shown]
  if not defaults then
    defaults = {}
    for k, v in pairs(shown) do defaults[k] = v end
    originals[shown] = defaults
  end
  local out = {}
  for k, v in pairs(defaults) do out[k] = v end
  for k, v in pairs(given or {}) do
    if defaults[k] == nil then error(mission .. ": unknown parameter '" .. tostring(k) .. "'", 3) end
    -- false stands for "not given" where a number is optional (e.g. a search point).
    if defaults[k] ~= false and type(v) ~= type(defaults[k]) then
      error(string.format("%s: parameter '%s' must be a %s, got %s", mission, k, type(defaults[k]), type(v)), 3)
    end
    out[k] = v
  end
  for k, v in pairs(out) do shown[k] = v end
  return out
end

return params
