-- m:gaf hands methods other than "dlm" to the model method _gaf_<method>.
local t = require("ttail.tap").new()
local m = ttail.case("goland", { nspan = 8, nchord = 4 })
local k = 0.05
local Qd = m:gaf{ method = "dlm", k = k, nmodes = 2 }
local Qu = m:gaf{ method = "uvlm", k = k, nmodes = 2 }
local Qdirect = m:_gaf_uvlm{ k = k, nmodes = 2 }
local same, close = true, true
local scale = 0
for i = 1, 2 do for j = 1, 2 do
  local a, b = Qd:get(i, j)
  scale = math.max(scale, math.sqrt(a * a + b * b))
end end
for i = 1, 2 do for j = 1, 2 do
  local ur, ui = Qu:get(i, j)
  local vr, vi = Qdirect:get(i, j)
  local dr, di = Qd:get(i, j)
  if ur ~= vr or ui ~= vi then same = false end
  if math.sqrt((ur - dr) ^ 2 + (ui - di) ^ 2) > 0.05 * scale then close = false end
end end
t:ok(same, "m:gaf{method='uvlm'} is m:_gaf_uvlm")
t:ok(close, "UVLM and DLM GAFs of the Goland wing within 5 % of max|Q| at k = 0.05")
t:raises(function() m:gaf{ method = "xyz", k = 0.1, nmodes = 2 } end,
  "gaf: method 'xyz' is not available %(\"dlm\".*\"uvlm\"", "unknown method lists the available ones")
local Qw = m:gaf{ method = "uvlm", k = k, nmodes = 2, wake = 5 }
t:ok(Qw.rows == 2, "m:gaf passes the UVLM's own options (wake) through")
t:raises(function() m:gaf{ method = "uvlm", k = k, nmodes = 2, wak = 5 } end, "unknown option 'wak'",
  "the dispatched method still rejects unknown options")
t:done()
