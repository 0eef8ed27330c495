-- The UVLM keeps the geometric part of its linear model with the model
-- (ttail-methods(7) 5.13): a call answered from it equals the uncached
-- call to 1e-12, a new incidence on the flat junction reuses it, and any
-- model edit drops it: after an edit that moves the flutter frequency by
-- much more than rounding, the cached call follows the edit.
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail")
-- to 400 m/s: after the edit below the flutter point is at 341 m/s (299
-- with the whole lattice's loads, te_loads = "lattice")
local V = { from = 60, to = 400, step = 10 }
local function run(o)
  o.method, o.V, o.rho, o.wake = "uvlm", V, 1.225, 4
  return assert(m:flutter(o))
end
local function gaf(o)
  o.method, o.k, o.wake = "uvlm", 0.1, 4
  return m:gaf(o)
end
local function maxdiff(A, B)
  local d, s = 0, 0
  for i = 1, A.rows do for j = 1, A.cols do
    local ar, ai = A:get(i, j)
    local br, bi = B:get(i, j)
    d = math.max(d, math.abs(ar - br), math.abs(ai - bi))
    s = math.max(s, math.abs(ar), math.abs(ai))
  end end
  return d / s
end

local cold = run{ incidence = 3, cache = false }
run{ incidence = -3 }                         -- fills the cache (flat: one lattice for every angle)
local warm = run{ incidence = 3 }
t:near(warm.speed, cold.speed, 1e-12, "cached == uncached flutter speed at a new incidence")
t:near(warm.frequency, cold.frequency, 1e-12, "cached == uncached flutter frequency")
local Qc, Qw = gaf{ incidence = 3, cache = false }, gaf{ incidence = 3 }
t:ok(maxdiff(Qw, Qc) <= 1e-12, "cached == uncached Q(k)", maxdiff(Qw, Qc))
local ext = run{ incidence = 3, junction = "extend", cache = false }
t:ok(math.abs(ext.speed / warm.speed - 1) > 0.02, "the cache keys the junction (extend differs)",
  ext.speed, warm.speed)
t:near(run{ incidence = 3, junction = "extend" }.speed, ext.speed, 1e-12, "extend, cached == uncached")

-- an edit: 1000 kg m2 more yaw inertia at the fin tip (the HTP's is 1557)
-- lowers the fin torsion frequency by a fifth, and the flutter frequency by
-- far more than any rounding
m:mass{ at = "fin.tip", mass = 1, inertia = { 0, 0, 1000 } }
local after = run{ incidence = 3 }
local fresh = run{ incidence = 3, cache = false }
t:ok(math.abs(after.frequency / warm.frequency - 1) > 0.1, "the edit moves the flutter frequency by more than 10 %",
  ("%.4f -> %.4f Hz"):format(warm.frequency, after.frequency))
t:near(after.speed, fresh.speed, 1e-12, "after the edit the cached call equals an uncached one: speed")
t:near(after.frequency, fresh.frequency, 1e-12, "and frequency")
t:done()
