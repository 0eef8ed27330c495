-- The DLM GAFs, Qjj and flutter speeds agree to 1e-12 (normwise:
-- max |dQ| / max |Q| per case) with the values of the code before the AIC
-- inverse was replaced by LU solves and the kernel was restructured
-- (tests/data/gaf_ref_values.txt, tests/data/gaf_ref_write.lua).
local t = require("ttail.tap").new()
local dir = ttail.srcdir .. "/tests/data/"
local cases = dofile(dir .. "gaf_ref_cases.lua")

local ref, order = {}, {}
do
  local f = assert(io.open(dir .. "gaf_ref_values.txt"))
  while true do
    local head = f:read("l")
    if not head then break end
    local name, n = head:match("^(%S+) (%d+)$")
    local v = {}
    for i = 1, tonumber(n) do v[i] = tonumber(f:read("l")) end
    ref[name] = v
    order[#order + 1] = name
  end
  f:close()
end

for _, c in ipairs(cases.list) do
  local name, r = c[1], ref[c[1]]
  if not r then
    t:ok(false, name .. ": no reference values")
  else
    local v = c[2]()
    local dmax, qmax = 0, 0
    for i = 1, #r do
      dmax = math.max(dmax, math.abs((v[i] or math.huge) - r[i]))
      qmax = math.max(qmax, math.abs(r[i]))
    end
    t:ok(#v == #r and dmax <= 1e-12 * qmax,
      ("%s: %d values within 1e-12 of the references (max |d| / max |ref| = %.2g)"):format(
        name, #r, dmax / qmax))
  end
end
t:done()
