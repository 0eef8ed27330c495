-- Figure 9 of the paper, term by term (ttail-methods(7) 8.8): the slopes
-- with angle of Im(Q12)/k and Im(Q21)/k at k = 0.1, csir, floor off, on
-- the canonical T-tail's modes and on the rigid HTP of cases/rigid_htp.lua
-- with and without a fin surface, next to the paper's ratios and the strip
-- theory of 8.3-8.4 evaluated with each mode's fin-tip motion; then the
-- slow finite-span convergence of Im(Q12)/k on the rigid HTP up to AR 80.
local k, d, rad = 0.1, 1, math.pi / 180
local CR = ttail.theodorsen(k)
local t0, w0 = os.clock(), os.time()

-- slopes per degree of Im(Q12)/k, Im(Q21)/k at incidence and aoa
local function slopes(m, extra)
  local function Q(key, ang)
    local o = { method = "csir", k = k, nmodes = 2, floor = false, [key] = ang }
    for kk, v in pairs(extra or {}) do o[kk] = v end
    return m:gaf(o)
  end
  local s = {}
  for _, key in ipairs { "incidence", "aoa" } do
    local P, M = Q(key, d), Q(key, -d)
    local function im(i, j)
      local _, a = P:get(i, j)
      local _, b = M:get(i, j)
      return (a - b) / (2 * d) / k
    end
    s[key] = { im(1, 2), im(2, 1) }
  end
  return s
end

-- strip theory (8.3, 8.4) of a rigid HTP (chord c, span b, yaw axis and
-- node at x = xa) moving with the node's motion of modes j and h:
-- per degree, a the lift slope per degree
local function strip_terms(a, c, b, xa, uj, tj, uh, th, aoa)
  local G, S, bref = c * b ^ 3 / 12, b * c, c / 2
  local l, la = 3 * c / 4, 7 * c ^ 2 / 16 - 3 * c * xa / 4
  local f = a / bref
  return {
    T3 = -f * G * tj[3] * th[1],                          -- frozen lift tilted by the roll rate
    T2 = aoa and -f * CR * G * tj[3] * th[1] or 0,         -- lift change tilted with the free stream
    T4 = -f * S * th[1] * (la * tj[3] + l * uj[2]),        -- roll rate across the chordwise vorticity
    Tq = f * G * tj[1] * th[3],                            -- fore-aft velocity, circulation frozen
    Tc = aoa and 0 or f * CR * G * tj[1] * th[3],          -- fore-aft velocity, circulation following it
    Ts = f * S * tj[1] * (l * uh[2] + la * th[3]) }        -- sideslip of the loaded HTP
end
local order = { "T3", "T2", "T4", "Tq", "Tc", "Ts" }
local function sum(t) local s = 0; for _, n in ipairs(order) do s = s + t[n] end; return s end

local function report(name, m, node, c, b, xa)
  local md = m:modes { n = 2 }
  local u1, r1 = md:shape(1, node)
  local u2, r2 = md:shape(2, node)
  local a = (m:steady { incidence = d }.CL.htp - m:steady { incidence = -d }.CL.htp) / (2 * d)
  local full, nofx = slopes(m), slopes(m, { chordwise = false })
  print(("%s: modes %s, %s; fin tip u_y %.4g %.4g, rx %.4g %.4g, rz %.4g %.4g"):format(name,
    md:describe(1), md:describe(2), u1[2], u2[2], r1[1], r2[1], r1[3], r2[3]))
  for _, pair in ipairs { { 1, "Im(Q12)/k", u1, r1, u2, r2 }, { 2, "Im(Q21)/k", u2, r2, u1, r1 } } do
    local i = pair[1]
    local si = strip_terms(a, c, b, xa, pair[3], pair[4], pair[5], pair[6], false)
    local sa = strip_terms(a, c, b, xa, pair[3], pair[4], pair[5], pair[6], true)
    local line = ""
    for _, n in ipairs(order) do line = line .. ("  %s %.3g/%.3g"):format(n, si[n], sa[n]) end
    print(("  %s slope per deg, incidence/aoa: csir %.4g/%.4g, no Fx %.4g/%.4g; strip (HTP only) %.4g/%.4g:%s"):format(
      pair[2], full.incidence[i], full.aoa[i], nofx.incidence[i], nofx.aoa[i], sum(si), sum(sa), line))
    local rc = i == 1 and full.aoa[i] / full.incidence[i] or full.incidence[i] / full.aoa[i]
    local rs = i == 1 and sum(sa) / sum(si) or sum(si) / sum(sa)
    print(("  %s ratio %s: csir %.3f, strip (HTP only) %.3f%s"):format(pair[2], i == 1 and "aoa/incidence" or "incidence/aoa",
      rc, rs, name == "canonical_ttail" and (i == 1 and ", paper 4.24 (its strip theory 4)" or ", paper 1.98 (its strip theory 2)") or ""))
  end
end

report("canonical_ttail", ttail.case("canonical_ttail"), "fin.tip", 2, 8, 0.5)
report("rigid_htp AR 4, fin post", ttail.case("rigid_htp", { AR = 4 }), "fin_tip", 2, 8, 0.5)
report("rigid_htp AR 4, fin surface", ttail.case("rigid_htp", { AR = 4, fin = "surface" }), "fin_tip", 2, 8, 0.5)

print("rigid HTP, csir / strip theory of Im(Q12)/k slope (finite-span convergence, 8.6):")
for _, AR in ipairs { 4, 8, 12, 20, 40, 80 } do
  local m = ttail.case("rigid_htp", { AR = AR })
  local md = m:modes { n = 2 }
  local u1, r1 = md:shape(1, "fin_tip")
  local u2, r2 = md:shape(2, "fin_tip")
  local a = (m:steady { incidence = d }.CL.htp - m:steady { incidence = -d }.CL.htp) / (2 * d)
  local s = slopes(m)
  local si = sum(strip_terms(a, 2, 2 * AR, 0.5, u1, r1, u2, r2, false))
  local sa = sum(strip_terms(a, 2, 2 * AR, 0.5, u1, r1, u2, r2, true))
  local eta = AR / (AR + 4)
  print(("  AR %2d: incidence %.3f, aoa %.3f, AoA/incidence %.3f (strip %.3f); AR/(AR+4) = %.3f"):format(AR,
    s.incidence[1] / si, s.aoa[1] / sa, s.aoa[1] / s.incidence[1], sa / si, eta))
end
print(("fig9 bench: %.1f s CPU, %d s wall"):format(os.clock() - t0, os.time() - w0))
