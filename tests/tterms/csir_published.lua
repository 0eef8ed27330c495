-- CSIR's published model (csir_model = "published", ttail-methods(7) 4.8):
-- the steady horseshoes turned whole with the surface and the box pressure
-- taken as circulation, as ttail had CSIR before. Unloaded it is the
-- default CSIR (both are the DLM); loaded it differs, and without
-- quadratic modes and chordwise forces its flutter speed falls with the
-- whole tail's angle of attack as the paper's figure 8 says (the default
-- CSIR's is nearly flat, 8.9). Its basis has its own place in the cache.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local function close(A, B)
  local d, n = 0, 0
  for i = 1, A.rows do
    for j = 1, A.cols do
      local ar, ai = A:get(i, j)
      local br, bi = B:get(i, j)
      d, n = math.max(d, math.abs(ar - br), math.abs(ai - bi)), math.max(n, math.abs(br), math.abs(bi))
    end
  end
  return d / n
end
local g = { method = "csir", k = 0.1, nmodes = 2 }
local function gaf(o)
  local c = {}
  for k, v in pairs(g) do c[k] = v end
  for k, v in pairs(o) do c[k] = v end
  return m:gaf(c)
end
t:ok(close(gaf { csir_model = "published" }, gaf {}) < 1e-12, "unloaded: the published model is the default CSIR")
local P9, D9 = gaf { incidence = -9, csir_model = "published" }, gaf { incidence = -9 }
local d9 = close(P9, D9)
t:ok(d9 > 0.01, "at -9 deg incidence the two models differ", d9)
-- the cache keeps the two bases apart: the same numbers in any order and
-- computed directly
t:ok(close(gaf { incidence = -9, csir_model = "published" }, P9) == 0, "published again: the same from the cache")
t:ok(close(gaf { incidence = -9, csir_model = "published", cache = false }, P9) < 1e-10,
  "published, computed directly: the cached sum", close(gaf { incidence = -9, csir_model = "published", cache = false }, P9))
t:ok(close(gaf { incidence = -9 }, D9) == 0, "the default again: unchanged by the published basis")

-- figure 8's trend (quick mesh, floor off, no hij, no Fx): measured
-- 196.9 195.5 192.6 188.3 174.9 m/s at aoa -9, -3, 0, 3, 9 (default CSIR
-- 176.5 190.2 192.6 191.5 180.2)
local want = { [-9] = 196.9, [-3] = 195.5, [0] = 192.6, [3] = 188.3, [9] = 174.9 }
local prev, falls = math.huge, true
for _, a in ipairs { -9, -3, 0, 3, 9 } do
  local r = assert(m:flutter { method = "csir", quadratic = false, chordwise = false, aoa = a, floor = false,
    rho = 1.225, V = { from = 40, to = 420, step = 10 }, csir_model = "published", progress = false,
    kref = { 0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0, 1.5, 2.0 }, boxes_per_wavelength = 8 })
  t:near(r.speed, want[a], 0.005, ("published, no hij, no Fx, aoa %+d: flutter speed"):format(a))
  falls = falls and r.speed < prev
  prev = r.speed
  if a == 9 then
    t:ok(r.toggles:find("csir_model=published", 1, true), "r.toggles names the published model", r.toggles)
  end
end
t:ok(falls, "the speed falls with the angle of attack, as the paper's figure 8")

t:raises(function() m:gaf { method = "aim", k = 0.1, nmodes = 2, csir_model = "published" } end,
  "m:gaf: option 'csir_model' applies to method \"csir\" only", "aim refuses csir_model")
t:raises(function() m:flutter { method = "dlm", csir_model = "published" } end,
  "m:flutter: option 'csir_model' applies to method \"csir\" only", "dlm refuses csir_model")
t:raises(function() gaf { csir_model = "paper" } end, "option 'csir_model' must be \"ttail\" or \"published\"",
  "an unknown model named")
t:done()
