-- AiM supplementary terms (src/tterms/coef.c, ttail-methods(7) 4.2): structure of the
-- appended matrix Q_TT = Q_aim - Q_dlm on the loaded canonical T-tail, the
-- paper's figure 7(c) (AiM against CSIR without quadratic modes and
-- chordwise forces, imaginary parts at k = 0.1) and the flutter trend.
local t = require("ttail.tap").new()
local m = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local ks = { 0, 0.1, 0.5 }
local o = { k = ks, nmodes = 3, incidence = 5, floor = true }
-- the DLM part is the standard DLM of the surfaces without incidence
local d = m:gaf{ k = ks, nmodes = 3, floor = true }
local function aim(extra)
  local p = {}
  for k, v in pairs(o) do p[k] = v end
  for k, v in pairs(extra or {}) do p[k] = v end
  p.method = "aim"
  return m:gaf(p)
end
local function delta(A, B, i, j) local r, im = A:get(i, j); local r2, i2 = B:get(i, j); return r - r2, im - i2 end

-- The paper variant's terms are the steady load times the motion:
-- tilting, sideslip angle and quadratic modes real and independent of k,
-- the velocity terms imaginary and proportional to k. The default's hold
-- the DLM's circulation change too (in the steady flow and through its
-- induced velocity), which depends on k: at k = 0 they are real.
do
  local a = aim { terms = "strip" }
  local imerr, scale = 0, 0
  for i = 1, 3 do for j = 1, 3 do
    local r0, i0 = delta(a[1], d[1], i, j)
    scale = math.max(scale, math.abs(r0))
    imerr = math.max(imerr, math.abs(i0))
  end end
  t:ok(scale > 0 and imerr <= 1e-12 * scale, "strip: Q_TT(k = 0) is real", imerr)
end
for _, terms in ipairs { "paper" } do
  local a = aim { terms = terms }
  local reerr, imerr, lin, scale = 0, 0, 0, 0
  for i = 1, 3 do for j = 1, 3 do
    local r0, i0 = delta(a[1], d[1], i, j)
    local r1, i1 = delta(a[2], d[2], i, j)
    local r5, i5 = delta(a[3], d[3], i, j)
    scale = math.max(scale, math.abs(r0), math.abs(i5))
    reerr = math.max(reerr, math.abs(r1 - r0), math.abs(r5 - r0))
    imerr = math.max(imerr, math.abs(i0))
    lin = math.max(lin, math.abs(i5 - 5 * i1))
  end end
  t:ok(scale > 0, terms .. ": the terms are present at 5 deg", scale)
  t:ok(reerr <= 1e-12 * scale, terms .. ": Re(Q_TT) does not depend on k", reerr)
  t:ok(imerr <= 1e-12 * scale, terms .. ": Q_TT(k = 0) is real", imerr)
  t:ok(lin <= 1e-12 * scale, terms .. ": Im(Q_TT) is proportional to k", lin)
end

-- cv: Q(cv) - Q(0) is imaginary and proportional to cv, at incidence and,
-- for the paper variant only, at angle of attack (the load of aoa has no
-- circulation following the airspeed, 4.2 and 8.4)
for _, case in ipairs { { "strip", "incidence", true }, { "paper", "incidence", true }, { "strip", "aoa", false },
  { "paper", "aoa", true } } do
  local function q(cv) return aim { terms = case[1], cv = cv, k = 0.1, incidence = case[2] == "incidence" and 5 or 0,
    aoa = case[2] == "aoa" and 5 or 0 } end
  local q1, q2, q3 = q(0), q(1), q(2)
  local re, prop, size = 0, 0, 0
  for i = 1, 3 do for j = 1, 3 do
    local r31, i31 = delta(q3, q1, i, j)
    local _, i21 = delta(q2, q1, i, j)
    re = math.max(re, math.abs(r31)); prop = math.max(prop, math.abs(i31 - 2 * i21))
    size = math.max(size, math.abs(i31))
  end end
  if case[3] then
    t:ok(size > 0 and re <= 1e-14 and prop <= 1e-12 * size,
      ("%s at %s: cv term imaginary, proportional to cv"):format(case[1], case[2]), size)
  else
    t:near(size, 0, 1e-15, ("%s at %s: cv has no effect (circulation fixed by the free stream's angle)")
      :format(case[1], case[2]), true)
  end
end
t:raises(function() m:gaf { method = "aim", k = 0.1, nmodes = 2, terms = "exact" } end,
  "m:gaf: option 'terms' must be \"strip\" or \"paper\" %(got \"exact\"%)", "terms: unknown value named")
t:raises(function() m:gaf { method = "csir", k = 0.1, nmodes = 2, terms = "paper" } end,
  "m:gaf: option 'terms' applies to method \"aim\" only", "terms: aim only")

-- Figure 7(c) of the paper: AiM and CSIR without quadratic modes and
-- chordwise forces, the change of Im(Q) from 0 to -9 and +9 deg, floor on,
-- k = 0.1, on the default mesh: every entry within 30 % (measured: Q11
-- 0.93 and 0.83 of CSIR's, Q12 1.00 and 0.99, Q21 1.03 and 1.04, Q22 0.99
-- and 1.00). The paper variant has neither the in-plane force of the
-- rolling HTP's chordwise vorticity (T4) nor the fin's circulation in the
-- HTP's steady flow that partly cancels it (tests/tterms/strip_rigid_htp.lua):
-- its Im(Q12) has the opposite sign, ten times smaller, and its Im(Q22)
-- the opposite sign (7.3).
do
  local mc = ttail.case("canonical_ttail")
  local function Im(meth, inc, terms)
    local q = mc:gaf { method = meth, k = 0.1, nmodes = 3, incidence = inc, floor = true, quadratic = false,
      chordwise = false, terms = terms }
    local r = {}
    for _, ij in ipairs { { 1, 1 }, { 1, 2 }, { 2, 1 }, { 2, 2 } } do
      local _, im = q:get(ij[1], ij[2])
      r[ij[1] * 10 + ij[2]] = im
    end
    return r
  end
  local base = { aim = Im("aim", 0), csir = Im("csir", 0), paper = Im("aim", 0, "paper") }
  for _, inc in ipairs { -9, 9 } do
    local a, c, p = Im("aim", inc), Im("csir", inc), Im("aim", inc, "paper")
    local da, dc, dp = {}, {}, {}
    for key in pairs(a) do
      da[key], dc[key], dp[key] = a[key] - base.aim[key], c[key] - base.csir[key], p[key] - base.paper[key]
    end
    print(("# %+d deg, change of Im(Q): aim %s | csir %s | aim paper %s"):format(inc,
      ("%.2e %.2e %.2e %.2e"):format(da[11], da[12], da[21], da[22]),
      ("%.2e %.2e %.2e %.2e"):format(dc[11], dc[12], dc[21], dc[22]),
      ("%.2e %.2e %.2e %.2e"):format(dp[11], dp[12], dp[21], dp[22])))
    for _, key in ipairs { 11, 12, 21, 22 } do
      t:near(da[key], dc[key], 0.30, ("%+d deg: Im(Q%d) of aim within 30 %% of csir's (figure 7c): %.3f")
        :format(inc, key, da[key] / dc[key]))
    end
    t:ok(dp[12] * dc[12] < 0 and math.abs(dp[12]) < 0.15 * math.abs(dc[12]) and dp[22] * dc[22] < 0,
      ("%+d deg: the paper variant's Im(Q12) has the opposite sign, ten times smaller, and Im(Q22) the "
      .. "opposite sign"):format(inc))
  end
end

-- m:flutter on the default mesh: with every term (floor off) AiM's flutter
-- speed is not monotonic in HTP incidence, as CSIR's and the UVLM's are not
-- (the paper's figure 5), its maximum at +3 deg, and within 17 % of CSIR's
-- at every incidence, 10 % from -6 to +6 deg (what AiM lacks, the
-- enhanced boundary condition, 7.3). The paper variant falls steadily
-- (7.3). Every AiM result says what it lacks. Without quadratic modes and
-- chordwise forces, floor on (the paper's figure 7a), within 10 % of CSIR
-- from -6 to +9 deg.
do
  local mc = ttail.case("canonical_ttail")
  local incs = { -9, -6, -3, 0, 3, 6, 9 }
  local sp = { strip = {}, paper = {}, csir = {} }
  local toggles
  for _, terms in ipairs { "strip", "paper", "csir" } do
    for i, inc in ipairs(incs) do
      local r = mc:flutter { method = terms == "csir" and "csir" or "aim", rho = 1.225,
        V = { from = 60, to = 400, step = 5 }, floor = false, incidence = inc, nmodes = 4,
        terms = terms ~= "csir" and terms or nil, progress = false }
      sp[terms][i] = r.speed
      if terms == "strip" and inc == 3 then toggles = r.toggles end
    end
    print(("# aim %s, floor off, 4 modes, -9..9 deg: %s m/s"):format(terms,
      table.concat((function() local s = {} for i, v in ipairs(sp[terms]) do s[i] = ("%.0f"):format(v) end return s end)(), " ")))
  end
  local s = sp.strip
  t:ok(s[5] > s[4] and s[5] > s[6] and s[4] > s[1] and s[7] > s[1],
    "aim: flutter speed highest at +3 deg, not monotonic in incidence (paper figure 5)")
  local falls = true
  for i = 2, #incs do falls = falls and sp.paper[i] < sp.paper[i - 1] end
  t:ok(falls, "aim paper variant: flutter speed falls steadily with incidence (7.3)")
  for i, inc in ipairs(incs) do
    local tol = math.abs(inc) <= 6 and 0.10 or 0.17
    t:near(s[i], sp.csir[i], tol, ("aim at %+d deg within %d %% of csir (%.1f, %.1f m/s)"):format(inc, tol * 100,
      s[i], sp.csir[i]))
  end
  t:ok(toggles:find("terms=strip(kj,v0,dv,follow)", 1, true) and toggles:find("unvalidated=no-bc", 1, true),
    "r.toggles names AiM's terms and what they lack: " .. toggles)
  for _, inc in ipairs { -6, -3, 0, 3, 6, 9 } do
    local v = {}
    for _, meth in ipairs { "aim", "csir" } do
      v[meth] = mc:flutter { method = meth, rho = 1.225, V = { from = 60, to = 400, step = 5 }, floor = true,
        quadratic = false, chordwise = false, incidence = inc, nmodes = 4, progress = false }.speed
    end
    t:near(v.aim, v.csir, 0.10, ("no hij, no Fx, floor on, %+d deg: aim within 10 %% of csir (%.1f, %.1f m/s, "
      .. "figure 7a)"):format(inc, v.aim, v.csir))
  end
end
t:done()
