-- Strip-theory checks of the T-tail terms (ttail-methods(7) 8) on the
-- rigid HTP of cases/rigid_htp.lua: mode 1 yaws it about the fin axis,
-- mode 2 rolls it about the fin root. The slopes with angle (HTP
-- incidence and whole-tail AoA, +-1 deg) of Im(Q12)/k, Im(Q21)/k and
-- Re(Q22) at k = 0.1, per radian of each mode's rotation, against the
-- closed forms of 8.3-8.5, for AR 4, 8, 12, 20 (printed), asserted at AR 20.
-- A method is one line of `methods`: its m:gaf options and, per derivative,
-- what it must do: "strip" (within 10 % at AR 20), or the documented
-- reason it differs (checked as such, so a change shows).
local t = require("ttail.tap").new()
local k, d = 0.1, 1                          -- reduced frequency; angle step [deg]
local rad = math.pi / 180
local CR = ttail.theodorsen(k)               -- Re C(k)
local ARs = { 4, 8, 12, 20 }

-- The UVLM (flat junction) also carries the lag of its wake's shape: with
-- quadratic modes its Re(Q22) keeps a slope of a few per cent of the
-- tilting term at k = 0.1 that vanishes as k -> 0 (checked at k = 0.01,
-- quad_tol), and its T4 at AR 4 is 22 % above strip theory (t4_tol).
-- AiM (4.2) is Kutta-Joukowski on the steady lattice in the lifting-line
-- flow (the steady v0 and the induced velocity of the DLM's circulation
-- change), so its T3 converges as CSIR's does (8.6); its paper variant has
-- no T2, T3, T4 and applies cv at AoA.
local methods = {
  { "csir", {}, q12_inc = "converging", q12_aoa = "converging", t2 = "strip", q21_inc = "strip",
    q21_aoa = "strip", q22 = "strip", t4 = "strip" },
  { "aim", {}, q12_inc = "converging", q12_aoa = "converging", t2 = "strip", q21_inc = "strip",
    q21_aoa = "strip", q22 = "strip", t4 = "strip" },
  { "aim", { terms = "paper" }, label = "aim (paper)", q12_inc = "none", q12_aoa = "none", t2 = "none",
    q21_inc = "strip", q21_aoa = "cv", q22 = "strip", t4 = "none" },
  { "uvlm", { junction = "flat" }, q12_inc = "converging", q12_aoa = "converging", t2 = "strip", q21_inc = "strip",
    q21_aoa = "converging", q22 = "strip", t4 = "strip", t4_tol = 0.25, quad_tol = 0.05 },
}

t:run("modes of the rigid HTP", function()
  local md = ttail.case("rigid_htp", { AR = 8 }):modes { n = 2 }
  t:near(md.frequency[1], 1.6, 1e-9, "mode 1 at 1.6 Hz (default yaw spring)")
  t:near(md.frequency[2], 2.9, 1e-9, "mode 2 at 2.9 Hz (default roll spring)")
  local u1, r1 = md:shape(1, "fin_tip")
  local u2, r2 = md:shape(2, "fin_tip")
  t:ok(r1[1] == 0 and r1[2] == 0 and r1[3] ~= 0 and u1[2] == 0, "mode 1 is a pure yaw about the fin axis")
  t:ok(r2[2] == 0 and r2[3] == 0 and r2[1] ~= 0, "mode 2 is a pure roll about x")
  t:near(u2[2], -6 * r2[1], 1e-12, "mode 2 rolls about the fin root (tip moves -h rx)")
  local I = 35 * 16 ^ 3 / 12 + 35 * 16 * 36
  t:near(md.omega[2] ^ 2 * I, ttail.case("rigid_htp", { AR = 8, k_yaw = 1e5 }):modes { n = 2 }.omega[2] ^ 2 * I,
    1e-9, "the roll mode does not depend on the yaw spring")
  t:raises(function() ttail.case("rigid_htp", { AR = 8, span = 10 }) end, "give option 'AR' or option 'span', not both",
    "AR and span together are refused")
  t:raises(function() ttail.case("rigid_htp", { ar = 8 }) end, "rigid_htp: unknown option 'ar'", "unknown option named")
end)

-- Strip theory (8.3-8.5), per rad of angle and of each mode's rotation:
-- a the HTP's lift slope, G = c b^3/12, S = b c, la the lever of the
-- chordwise bound vorticity about the yaw axis (flat plate, 8.4).
local function strip(a, c, b, h, xa)
  local G, S, bref = c * b ^ 3 / 12, b * c, c / 2
  local la = 7 * c ^ 2 / 16 - 3 * c * xa / 4
  return {
    q12_inc = -a * (G + S * la) / bref, q12_aoa = -a * (G * (1 + CR) + S * la) / bref,
    q21_inc = a * (G * (1 + CR) + S * la) / bref, q21_aoa = a * (G + S * la) / bref,
    q22 = a * h * S, q22_quad = 0 }
end

-- The same slopes from a method's GAFs.
local function measured(m, name, extra, th1, th2)
  local function Q(key, ang, quad)
    local o = { method = name, k = k, nmodes = 2, [key] = ang, quadratic = quad, floor = false }
    for kk, v in pairs(extra) do o[kk] = v end
    return m:gaf(o)
  end
  local r = {}
  for _, key in ipairs { "incidence", "aoa" } do
    local suffix = key == "aoa" and "_aoa" or "_inc"
    local P, M = Q(key, d, true), Q(key, -d, true)
    local function slope(A, B, i, j, im)
      local ar, ai = A:get(i, j)
      local br, bi = B:get(i, j)
      return ((im and ai or ar) - (im and bi or br)) / (2 * d * rad)
    end
    r["q12" .. suffix] = slope(P, M, 1, 2, true) / k / (th1 * th2)
    r["q21" .. suffix] = slope(P, M, 2, 1, true) / k / (th1 * th2)
    r["q22_quad" .. suffix] = slope(P, M, 2, 2) / th2 ^ 2
    P, M = Q(key, d, false), Q(key, -d, false)
    r["q22" .. suffix] = slope(P, M, 2, 2) / th2 ^ 2
  end
  return r
end

-- T4 alone (8.3): chordwise forces off leave of Im(Q12)/k the lateral force
-- of the roll's vertical velocity across the chordwise bound vorticity,
-- a S la / bref, 3/AR**2 of the rest: checked at AR 4, where it is largest.
local function t4_check(meth)
  local m = ttail.case("rigid_htp", { AR = 4 })
  local md = m:modes { n = 2 }
  local _, r1 = md:shape(1, "fin_tip")
  local _, r2 = md:shape(2, "fin_tip")
  local a = (m:steady { incidence = d, floor = false }.CL.htp - m:steady { incidence = -d, floor = false }.CL.htp)
    / (2 * d * rad)
  local function Q(ang)
    local o = { method = meth[1], k = k, nmodes = 2, incidence = ang, chordwise = false, floor = false }
    for kk, v in pairs(meth[2]) do o[kk] = v end
    local _, im = m:gaf(o):get(1, 2)
    return im
  end
  local got = (Q(d) - Q(-d)) / (2 * d * rad) / k / (r1[3] * r2[1])
  local c, b = 2, 8
  local want = -a * b * c * (7 * c ^ 2 / 16 - 3 * c * 0.5 / 4) / (c / 2)
  if meth.t4 == "strip" then
    local tol = meth.t4_tol or 0.10
    t:near(got, want, tol, ("%s: Im(Q12)/k without chordwise forces (T4) within %d %% of strip theory at AR 4")
      :format(meth.label or meth[1], tol * 100))
  else
    t:near(got, 0, 1e-9 * math.abs(want), (meth.label or meth[1]) .. ": no T4 term (8.7)", true)
  end
  print(("# %s: T4 at AR 4: %.4g, strip theory %.4g"):format(meth.label or meth[1], got, want))
end

local results = {}   -- [method][AR] = { measured, strip, a }
for _, AR in ipairs(ARs) do
  local m = ttail.case("rigid_htp", { AR = AR })
  local md = m:modes { n = 2 }
  local _, r1 = md:shape(1, "fin_tip")
  local _, r2 = md:shape(2, "fin_tip")
  local a = (m:steady { incidence = d, floor = false }.CL.htp - m:steady { incidence = -d, floor = false }.CL.htp)
    / (2 * d * rad)
  local s = strip(a, 2, 2 * AR, 6, 0.5)
  for _, meth in ipairs(methods) do
    local name = meth.label or meth[1]
    results[name] = results[name] or {}
    results[name][AR] = { measured(m, meth[1], meth[2], r1[3], r2[1]), s, a }
  end
end

local rows = { { "q12_inc", "q12_inc" }, { "q12_aoa", "q12_aoa" }, { "q21_inc", "q21_inc" },
  { "q21_aoa", "q21_aoa" }, { "q22_inc", "q22" }, { "q22_aoa", "q22" } }
for _, meth in ipairs(methods) do
  local name = meth.label or meth[1]
  print(("# %s / strip theory, k = %g (AR %s):"):format(name, k, table.concat(ARs, ", ")))
  for _, row in ipairs(rows) do
    local line = ""
    for _, AR in ipairs(ARs) do
      local r = results[name][AR]
      line = line .. ("  %6.3f"):format(r[1][row[1]] / r[2][row[2]])
    end
    print(("#   %-8s%s   (AR 20: %.4g, strip %.4g)"):format(row[1], line, results[name][20][1][row[1]],
      results[name][20][2][row[2]]))
  end
  local r20, s20 = results[name][20][1], results[name][20][2]
  local scale, qt = math.abs(s20.q22), meth.quad_tol or 0.01
  t:near(r20.q22_quad_inc, 0, qt * scale, ("%s: Re(Q22) slope with quadratic modes under %g %% of the tilting "
    .. "term (tilt + quadratic, 8.5)"):format(name, qt * 100), true)
  t:near(r20.q22_quad_aoa, 0, qt * scale, name .. ": the same at AoA", true)
  for _, key in ipairs { "q12_inc", "q12_aoa", "q21_inc", "q21_aoa", "q22" } do
    local want = meth[key]
    local keys = key == "q22" and { "q22_inc", "q22_aoa" } or { key }
    for _, mk in ipairs(keys) do
      local got, ref = r20[mk], s20[key]
      if want == "strip" then
        t:near(got, ref, 0.10, ("%s: %s slope within 10 %% of strip theory at AR 20"):format(name, mk))
      elseif want == "converging" then
        -- slow finite-span convergence (8.6): monotone towards 1 from AR 8
        local prev, mono = 0, true
        for _, AR in ipairs(ARs) do
          if AR >= 8 then
            local ratio = results[name][AR][1][mk] / results[name][AR][2][key]
            mono = mono and ratio > prev and ratio < 1
            prev = ratio
          end
        end
        t:ok(mono, ("%s: %s slope converges to strip theory from below as AR grows (8.6)"):format(name, mk))
      elseif want == "none" then
        t:near(got, 0, 1e-9 * math.abs(ref), ("%s: no %s term (no chordwise forces, 8.7)"):format(name, mk), true)
      elseif want == "cv" then
        t:near(got, r20.q21_inc, 1e-9, ("%s: %s equals its incidence slope (cv applies at AoA too, 8.7)"):format(name, mk))
      end
    end
  end
  if meth.t2 == "strip" then
    -- the AoA-only term of Q12 (8.3, T2): the lift change of the roll rate
    -- tilted with the free stream, alpha times the roll damping
    local dT2 = r20.q12_aoa - r20.q12_inc
    t:near(dT2, s20.q12_aoa - s20.q12_inc, 0.10, name .. ": Im(Q12)/k, AoA minus incidence (T2) within 10 % at AR 20")
  end
  if meth.q21_aoa == "strip" then
    -- the incidence-only term of Q21 (8.4): the circulation following the airspeed
    t:near(r20.q21_inc - r20.q21_aoa, s20.q21_inc - s20.q21_aoa, 0.10,
      name .. ": Im(Q21)/k, incidence minus AoA (circulation following the airspeed) within 10 % at AR 20")
  end
  t4_check(meth)
end

-- CSIR and the UVLM, two discretisations of the same first-order physics,
-- within 10 % of each other at AR 20 in every slope, including those that
-- converge slowly to strip theory (8.6, 8.7).
for _, key in ipairs { "q12_inc", "q12_aoa", "q21_inc", "q21_aoa", "q22_inc", "q22_aoa" } do
  local c, u = results.csir[20][1][key], results.uvlm[20][1][key]
  t:near(u, c, 0.10, ("uvlm and csir: %s slope within 10 %% of each other at AR 20 (%.4g, %.4g)"):format(key, u, c))
end

-- T4 with the fin as a lifting surface (8.7): the fin's circulation change
-- in the HTP's steady induced flow v0 carries a lateral load against T4:
-- at AR 4 AiM and CSIR (both with v0 in their Kutta-Joukowski loads) fall
-- to 0.42 of strip theory, the UVLM to 0.50 (0.59 with the whole trailing-edge
-- loads on the surface, te_loads = lattice, which moves to 0.55 on twice the
-- chordwise boxes while the default's 0.50 stays); AiM's paper variant has
-- neither (the sign of its Im(Q12) on the canonical T-tail, 7.3).
do
  local m = ttail.case("rigid_htp", { AR = 4, fin = "surface" })
  local md = m:modes { n = 2 }
  local _, r1 = md:shape(1, "fin_tip")
  local _, r2 = md:shape(2, "fin_tip")
  local a = (m:steady { incidence = d, floor = false }.CL.htp - m:steady { incidence = -d, floor = false }.CL.htp)
    / (2 * d * rad)
  local want = -a * 8 * 2 * (7 * 4 / 16 - 3 * 2 * 0.5 / 4)
  local got = {}
  for _, meth in ipairs { { "aim", {} }, { "csir", {} }, { "uvlm", { junction = "flat" } } } do
    local function Q(ang)
      local o = { method = meth[1], k = k, nmodes = 2, incidence = ang, chordwise = false, quadratic = false,
        floor = false }
      for kk, v in pairs(meth[2]) do o[kk] = v end
      local _, im = m:gaf(o):get(1, 2)
      return im
    end
    got[meth[1]] = (Q(d) - Q(-d)) / (2 * d * rad) / k / (r1[3] * r2[1]) / want
    print(("# %s: T4 at AR 4 with the fin surface: %.3f of strip theory"):format(meth[1], got[meth[1]]))
  end
  t:near(got.aim, got.csir, 0.02, "aim: T4 with the fin surface as csir's (the fin in the HTP's steady field)")
  t:near(got.csir, 0.42, 0.05, "csir: T4 with the fin surface 0.42 of strip theory (the fin's interference)")
  t:near(got.uvlm, 0.50, 0.05, "uvlm: T4 with the fin surface 0.50 of strip theory (the fin's interference)")
end

-- the UVLM's Re(Q22) slope with quadratic modes is the lag of its wake's
-- shape: at k = 0.01 under 1 % of the tilting term
do
  local m = ttail.case("rigid_htp", { AR = 20 })
  local md = m:modes { n = 2 }
  local _, r2 = md:shape(2, "fin_tip")
  local function Q(ang)
    return m:gaf { method = "uvlm", k = 0.01, nmodes = 2, incidence = ang, quadratic = true, floor = false }
  end
  local P, M = Q(d), Q(-d)
  local slope = (P:get(2, 2) - M:get(2, 2)) / (2 * d * rad) / r2[1] ^ 2
  local ref = results.uvlm[20][2].q22
  t:near(slope, 0, 0.01 * math.abs(ref), ("uvlm: at k = 0.01 the Re(Q22) slope with quadratic modes is under 1 %% "
    .. "of the tilting term (%.3g of %.4g)"):format(slope, ref), true)
end
t:done()
