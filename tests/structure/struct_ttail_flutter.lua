-- Integration of the structure with the aerodynamics: the canonical T-tail's
-- modes, splined to its surfaces, give the paper's zero-incidence flutter
-- points with the standard DLM (paper table 2; at zero
-- incidence the DLM-based rows apply): floor off 201 m/s 1.77 Hz, floor on
-- 182 m/s 1.76 Hz (AiM), 5 %.
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail")
if type(ttail.flutter) ~= "function" or not m.gaf then
  t:skip("canonical T-tail flutter", "ttail.flutter or m:gaf is not in this build")
  t:done()
  return
end
local n = 4
local md = m:modes { n = n }
local M, K = {}, {}
for i = 1, n do
  M[i], K[i] = {}, {}
  for j = 1, n do
    M[i][j] = i == j and md.genmass[i] or 0
    K[i][j] = i == j and md.genmass[i] * md.omega[i] ^ 2 or 0
  end
end
for _, c in ipairs { { false, 201, 1.77 }, { true, 182, 1.76 } } do
  local floor = c[1]
  local r = ttail.flutter { M = ttail.matrix(M), K = ttail.matrix(K), bref = m.bref, rho = 1.225,
    Q = function(k) return m:gaf { k = k, nmodes = n, floor = floor } end,
    V = { from = 120, to = 300, step = 10 } }
  local what = floor and "floor on" or "floor off"
  t:ok(r and r.speed, what .. ": a flutter point in 120-300 m/s")
  if r and r.speed then
    t:near(r.speed, c[2], 0.05, ("%s: flutter speed %.1f m/s within 5 %% of %d m/s"):format(what, r.speed, c[2]))
    t:near(r.frequency, c[3], 0.05, ("%s: flutter frequency %.3f Hz within 5 %% of %.2f Hz"):format(what,
      r.frequency, c[3]))
    t:ok(r.mode == 1 and md:describe(1) == "fin torsion", what .. ": the fin torsion branch goes unstable")
  end
end
t:done()
