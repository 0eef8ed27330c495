-- Policy of the aero area in Lua: presentation of steady VLM results.
-- m:steady (src/lua/l_aero.c) builds the result table and passes it through
-- aero.steady, which gives it its methods and printing.
local aero = {}

local steady_mt = {}

-- self of a steady-result method: a result of m:steady, else an error
-- naming the method (not a runtime error inside this file).
local function check(st, func)
  if getmetatable(st) ~= steady_mt then
    error(("%s: self must be a result of m:steady (got %s)"):format(func, type(st)), 0)
  end
end

steady_mt.__index = {
  --- One entry per box: {surface=, point=, force=, dcp=, gamma=}.
  loads = function(st)
    check(st, "steady:loads")
    return st.boxloads
  end,
}

function steady_mt.__tostring(st)
  check(st, "steady:__tostring")
  local names = {}
  for name in pairs(st.CL) do names[#names + 1] = name end
  table.sort(names)
  local lines = { ("steady VLM: V %.6g m/s, rho %.6g kg/m3, q %.6g Pa"):format(st.V, st.rho, st.q) }
  lines[#lines + 1] = ("  %-16s %12s %14s %12s"):format("surface", "CL", "lift [N]", "area [m2]")
  for _, name in ipairs(names) do
    lines[#lines + 1] = ("  %-16s %12.6f %14.6g %12.6g"):format(name, st.CL[name], st.lift[name], st.area[name])
  end
  return table.concat(lines, "\n")
end

function aero.steady(st)
  return setmetatable(st, steady_mt)
end

return aero
