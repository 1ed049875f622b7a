-- params.lua — Mission parameters: defaults, overridden by what the caller gives, checked.
--
--   local P = params.merge(M.params, given, "wall_follow")
--
-- An unknown name or a value of another type than the default is an error naming the
-- mission and the parameter (a misspelt parameter must not be silently ignored).
local params = {}

function params.merge(defaults, given, mission)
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
  return out
end

return params
