-- m:gaf dispatches on its method through the one table of methods
-- (ttail.methods); every method names itself m:gaf in its errors.
local t = require("ttail.tap").new()
local m = ttail.case("goland", { nspan = 8, nchord = 4 })
local k = 0.05
local Qd = m:gaf{ method = "dlm", k = k, nmodes = 2 }
local Qu = m:gaf{ method = "uvlm", k = k, nmodes = 2 }
local close = true
local scale = 0
for i = 1, 2 do for j = 1, 2 do
  local a, b = Qd:get(i, j)
  scale = math.max(scale, math.sqrt(a * a + b * b))
end end
for i = 1, 2 do for j = 1, 2 do
  local ur, ui = Qu:get(i, j)
  local dr, di = Qd:get(i, j)
  if math.sqrt((ur - dr) ^ 2 + (ui - di) ^ 2) > 0.05 * scale then close = false end
end end
t:ok(close, "UVLM and DLM GAFs of the Goland wing within 5 % of max|Q| at k = 0.05")
local names = {}
for i, e in ipairs(ttail.methods) do names[i] = e.name end
t:ok(table.concat(names, " ") == "dlm aim csir uvlm", "ttail.methods lists the methods", table.concat(names, " "))
t:ok(getmetatable(m).methods._gaf_uvlm == nil and getmetatable(m).methods._flutter_uvlm == nil,
  "no hidden per-method model methods")
t:raises(function() m:gaf{ method = "xyz", k = 0.1, nmodes = 2 } end,
  "m:gaf: unknown method 'xyz' %(available: dlm, aim, csir, uvlm%)", "unknown method lists the available ones")
local Qw = m:gaf{ method = "uvlm", k = k, nmodes = 2, wake = 5 }
t:ok(Qw.rows == 2, "m:gaf passes the UVLM's own options (wake) through")
t:raises(function() m:gaf{ method = "uvlm", k = k, nmodes = 2, wak = 5 } end, "m:gaf: unknown option 'wak'",
  "the dispatched method still rejects unknown options")
t:done()
