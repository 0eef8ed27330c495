-- With no steady load the UVLM and the DLM discretise one linear problem:
-- on a rigid AR 4 wing on plunge and pitch springs, refining chord and span
-- together, both converge at first order in the box size (the span-wise
-- error: the UVLM's chord-wise one is second order, ttail-methods(7)
-- 5.14), and the
-- Richardson limits of the two finest meshes agree within 0.5 % (norm of
-- the difference over the norm of Q) at k = 0.05, 0.1 and 0.3. The wake of
-- exact convection is timed like the discrete one (ttail-methods(7), the
-- UVLM's wake): their flutter speeds agree. The parabolic DLM's limit is
-- printed beside: Laschka's fit of the kernel integral falls 3.7 % short of
-- the exact integral (ttail-methods(7), the DLM kernel), which moves the
-- out-of-phase parts by about 1 % of Q at k = 0.3; the quartic scheme's
-- fit does not.
local t = require("ttail.tap").new()

local function wing(nchord, nspan)
  local m = ttail.model{ name = "ar4", bref = 0.5 }
  m:node{ "ea", at = { 0.4, 0, 0 } }
  m:mass{ at = "ea", mass = 10, inertia = { 1, 1, 1 } }
  m:spring{ at = "ea", k = { 0, 0, 1e4, 0, 2e4, 0 } }
  m:clamp("ea", "1246")
  m:surface{ "wing", le = { { 0, -2, 0 }, { 0, 2, 0 } }, chord = { 1, 1 }, nspan = nspan,
    nchord = nchord, structure = "ea" }
  return m
end

local ks = { 0.05, 0.1, 0.3 }
local function gafs(m, opts)
  local Q = {}
  for i, k in ipairs(ks) do
    opts.k, opts.nmodes = k, 2
    local M = m:gaf(opts)
    Q[i] = {}
    for r = 1, 2 do for c = 1, 2 do
      local a, b = M:get(r, c)
      Q[i][#Q[i] + 1] = { a, b }
    end end
  end
  return Q
end
local function limit(coarse, fine)
  local L = {}
  for i = 1, #fine do
    L[i] = {}
    for e = 1, 4 do
      L[i][e] = { 2 * fine[i][e][1] - coarse[i][e][1], 2 * fine[i][e][2] - coarse[i][e][2] }
    end
  end
  return L
end
local function reldiff(A, B)
  local num, den = 0, 0
  for e = 1, 4 do
    num = num + (A[e][1] - B[e][1]) ^ 2 + (A[e][2] - B[e][2]) ^ 2
    den = den + B[e][1] ^ 2 + B[e][2] ^ 2
  end
  return math.sqrt(num / den)
end

local m8, m16 = wing(8, 32), wing(16, 64)
local u8, u16 = gafs(m8, { method = "uvlm" }), gafs(m16, { method = "uvlm" })
local q8, q16 = gafs(m8, { method = "dlm", scheme = "quartic" }), gafs(m16, { method = "dlm", scheme = "quartic" })
local p8, p16 = gafs(m8, { method = "dlm" }), gafs(m16, { method = "dlm" })
local ul, ql, pl = limit(u8, u16), limit(q8, q16), limit(p8, p16)
for i, k in ipairs(ks) do
  local d16, dl, dp = reldiff(u16[i], q16[i]), reldiff(ul[i], ql[i]), reldiff(ul[i], pl[i])
  print(("# k = %.2f: uvlm vs dlm (quartic) %.2f %% on 16 x 64 boxes, %.2f %% between the limits;"
    .. " vs dlm (parabolic) %.2f %%"):format(k, 100 * d16, 100 * dl, 100 * dp))
  t:ok(dl < 0.005, ("k = %.2f: the Richardson limits of uvlm and dlm (quartic) agree within 0.5 %%"):format(k), dl)
end
local u4 = gafs(wing(4, 16), { method = "uvlm" })
local ratio = reldiff(u4[2], u8[2]) / reldiff(u8[2], u16[2])
t:ok(ratio > 1.7 and ratio < 2.6, "k = 0.1: chord and span refined together, the uvlm converges at first order (successive changes halve)", ratio)

-- The canonical T-tail (zero incidence, floor off), chord and span refined
-- together from (8, 12, 24) to (16, 24, 48) boxes (chordwise, fin strips,
-- HTP strips), fin torsion and fin bending: the Richardson limits of the
-- GAFs agree within 0.5 % at k = 0.05, 0.1 and 0.3, and so do the flutter
-- speeds of the two modes on the limit GAFs (one structure, one p-k solver,
-- the GAFs interpolated linearly in k on the same list).
local ckl = { 0.01, 0.03, 0.05, 0.07, 0.09, 0.1, 0.12, 0.16, 0.22, 0.3 }
local mc = ttail.case("canonical_ttail", { nchord = 8, nspan = 12, htp_nspan = 24 })
local mf = ttail.case("canonical_ttail", { nchord = 16, nspan = 24, htp_nspan = 48 })
local function table_of(m, opts)
  local T = {}
  for i, k in ipairs(ckl) do
    opts.k, opts.nmodes, opts.floor = k, 2, false
    T[i] = m:gaf(opts)
  end
  return T
end
local function limit_of(C, F)
  local L = {}
  for i = 1, #ckl do
    L[i] = ttail.cmatrix(2, 2)
    for r = 1, 2 do for c = 1, 2 do
      local a, b = C[i]:get(r, c)
      local x, y = F[i]:get(r, c)
      L[i]:set(r, c, 2 * x - a, 2 * y - b)
    end end
  end
  return L
end
local function entries(M)
  local e = {}
  for r = 1, 2 do for c = 1, 2 do local a, b = M:get(r, c); e[#e + 1] = { a, b } end end
  return e
end
local UL = limit_of(table_of(mc, { method = "uvlm" }), table_of(mf, { method = "uvlm" }))
local QL = limit_of(table_of(mc, { method = "dlm", scheme = "quartic" }), table_of(mf, { method = "dlm", scheme = "quartic" }))
for i, k in ipairs(ckl) do
  if k == 0.05 or k == 0.1 or k == 0.3 then
    local dl = reldiff(entries(UL[i]), entries(QL[i]))
    print(("# canonical_ttail, k = %.2f: uvlm and dlm (quartic) limits %.2f %% apart"):format(k, 100 * dl))
    t:ok(dl < 0.005, ("canonical_ttail, k = %.2f: the Richardson limits of uvlm and dlm (quartic) agree within 0.5 %%")
      :format(k), dl)
  end
end
local md = mf:modes { n = 2 }
local Ks = ttail.matrix { { md.omega[1] ^ 2, 0 }, { 0, md.omega[2] ^ 2 } }
local Ms = ttail.matrix { { 1, 0 }, { 0, 1 } }
local function flutter_on(T)
  local function Q(k)
    local i = 1
    while i < #ckl - 1 and k > ckl[i + 1] do i = i + 1 end
    local w = (k - ckl[i]) / (ckl[i + 1] - ckl[i])
    local M = ttail.cmatrix(2, 2)
    for r = 1, 2 do for c = 1, 2 do
      local a, b = T[i]:get(r, c)
      local x, y = T[i + 1]:get(r, c)
      M:set(r, c, a + w * (x - a), b + w * (y - b))
    end end
    return M
  end
  return assert(ttail.flutter { M = Ms, K = Ks, Q = Q, bref = 1, rho = 1.225, V = { from = 100, to = 320, step = 5 } }).speed
end
local vu, vq = flutter_on(UL), flutter_on(QL)
print(("# canonical_ttail, two modes on the limit GAFs: uvlm %.2f, dlm (quartic) %.2f m/s"):format(vu, vq))
t:near(vu, vq, 0.005, "canonical_ttail: the flutter speeds on the two limits agree within 0.5 %")

-- exact and discrete convection time the wake alike
local can = ttail.case("canonical_ttail")
local V = { from = 150, to = 230, step = 5 }
local re = can:flutter{ method = "uvlm", V = V, floor = false }
local rd = can:flutter{ method = "uvlm", V = V, floor = false, convection = "discrete" }
print(("# canonical_ttail, floor off: uvlm exact %.2f m/s, discrete %.2f m/s"):format(re.speed, rd.speed))
t:near(re.speed, rd.speed, 1e-3, "exact and discrete convection agree within 0.1 %")
t:done()
