-- UVLM on the planar Goland wing: generalised forces against the DLM at low
-- reduced frequency (within 3 %), and the UVLM flutter
-- speed printed next to the DLM one and held as a regression value
-- (the 3-D methods side by side). On the case's default mesh (8 chordwise
-- boxes, 16 strips) the UVLM is within 3 % of SHARPy's 165.8 m/s and
-- within 0.5 % of its value on 24 chordwise boxes (second order in the
-- box chord, ttail-methods(7) 5.14).
local t = require("ttail.tap").new()

local g = ttail.case("goland", { nchord = 12, nspan = 16 })
local nm = 4
for _, k in ipairs{ 0.02, 0.05 } do
  local Qd = g:gaf{ k = k, nmodes = nm }
  local Qu = g:gaf{ method = "uvlm", k = k, nmodes = nm }
  local num, den, worst = 0, 0, 0
  local big = 0
  for i = 1, nm do for j = 1, nm do
    local a, b = Qd:get(i, j)
    big = math.max(big, math.sqrt(a * a + b * b))
  end end
  for i = 1, nm do for j = 1, nm do
    local a, b = Qd:get(i, j)
    local c, d = Qu:get(i, j)
    num = num + (a - c) ^ 2 + (b - d) ^ 2
    den = den + a * a + b * b
    -- elements above 10 % of the largest, each within 5 % of its modulus
    local mod = math.sqrt(a * a + b * b)
    if mod > 0.1 * big then worst = math.max(worst, math.sqrt((a - c) ^ 2 + (b - d) ^ 2) / mod) end
  end end
  local rel = math.sqrt(num / den)
  print(("# k = %g: |Q_uvlm - Q_dlm| / |Q_dlm| = %.4f, worst large element %.4f"):format(k, rel, worst))
  t:ok(rel < 0.03, ("k = %g: UVLM and DLM generalised forces within 3 %%"):format(k), rel)
  t:ok(worst < 0.05, ("k = %g: every large element within 5 %%"):format(k), worst)
end
t:raises(function() g:gaf{ method = "uvlm", nmodes = 2 } end, "m:gaf: option 'k'", "gaf: k is required")
local Ql = g:gaf{ method = "uvlm", k = { 0, 0.1 }, nmodes = 2 }
t:ok(#Ql == 2 and Ql[1].rows == 2, "gaf: a list of k gives a list of matrices")
local _, im0 = Ql[1]:get(1, 1)
t:ok(math.abs(im0) < 1e-12, "gaf: k = 0 is real (steady)", im0)

-- flutter: UVLM beside the DLM (same model), regression values
local V = { from = 100, to = 220, step = 5 }
local r = g:flutter{ method = "uvlm", V = V, rho = 1.02 }
print(("# Goland UVLM (12 x 16 boxes, exact wake): %.3f m/s, %.3f rad/s"):format(r.speed, 2 * math.pi * r.frequency))
local d
if g.flutter then
  d = g:flutter{ method = "dlm", V = V, rho = 1.02, nmodes = 6 }
else
  local md = g:modes{ n = 6 }
  local M, K = {}, {}
  for i = 1, 6 do
    M[i], K[i] = {}, {}
    for j = 1, 6 do M[i][j] = i == j and 1 or 0; K[i][j] = i == j and md.omega[i] ^ 2 or 0 end
  end
  local ks = { 0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.6 }
  local Q = g:gaf{ k = ks, nmodes = 6 }
  local tab = {}
  for i, k in ipairs(ks) do tab[i] = { k = k, Q = Q[i] } end
  d = ttail.flutter{ M = ttail.matrix(M), K = ttail.matrix(K), Q = tab, bref = g.bref or 0.9144, rho = 1.02, V = V }
end
print(("# Goland DLM (same mesh): %.3f m/s, %.3f rad/s"):format(d.speed, 2 * math.pi * d.frequency))
t:near(r.speed, d.speed, 0.03, "Goland: UVLM within 3 % of the DLM")
-- the regression values moved from 161.008 m/s, 72.280 rad/s when the
-- loads beyond the trailing edge were dropped (ttail-methods(7) 5.2): the
-- 12-box speed then rose to within 0.1 % of the 24-box one
t:near(r.speed, 167.741, 0.003, "Goland: UVLM flutter speed (regression)")
t:near(2 * math.pi * r.frequency, 69.850, 0.003, "Goland: UVLM flutter frequency [rad/s] (regression)")
t:ok(r.speed > 141, "Goland: above the strip-theory value, like the DLM")

-- the default mesh against SHARPy and a fine mesh
local g8 = ttail.case("goland")
local r8 = g8:flutter{ method = "uvlm", V = V, rho = 1.02 }
local r24 = ttail.case("goland", { nchord = 24 }):flutter{ method = "uvlm", V = V, rho = 1.02 }
print(("# Goland UVLM: default mesh (%s) %.2f m/s, 24 chordwise boxes %.2f m/s; SHARPy 165.8 m/s"):format(
  r8.mesh, r8.speed, r24.speed))
t:ok(r8.mesh:find("wing 16x8", 1, true), "Goland: the default mesh, 16 x 8 boxes", r8.mesh)
t:near(r8.speed, 165.8, 0.03, "Goland, default mesh: UVLM within 3 % of SHARPy's 165.8 m/s")
t:near(r8.speed, r24.speed, 0.005, "Goland, default mesh: within 0.5 % of 24 chordwise boxes")
t:done()
