-- The BAH wing (tests/data/bah_plane: CBARs of five properties, CONM2s
-- on RBE2 arms, an RBAR chain to the tail, CORD2R systems, AERO in ACSID
-- 2 with XZ symmetry, SPLINE2 over the wing grids and over rigidly linked
-- tail grids) read, against the f06 MSC Nastran printed for it.
local t = require("ttail.tap").new()
local dir = ttail.srcdir .. "/tests/data/bah_plane/"
local warnings = {}
local m = ttail.read_bdf(dir .. "bah_plane.bdf", { warn = function(w) warnings[#warnings + 1] = w end })
local joined = table.concat(warnings, "\n")
t:ok(joined:find("1 TABDMP1 card not used", 1, true) and joined:find("1 PARAM OPPHIPA card not used", 1, true)
  and joined:find("1 PARAM POST card not used", 1, true), "TABDMP1 (no SDAMP selects it) and two PARAMs named as unused", joined)
local f06 = assert(ttail.read_f06(dir .. "bah_plane.f06"))
local tab = f06.eigenvalues[1]
local md = m:modes { n = 8 }
local w = md.warnings and md.warnings[1] or ""
t:ok(w:find("2 zero%-frequency modes"), "free-free (SPC1 1246 at the root): two rigid-body modes reported", w)
t:ok(md.frequency[1] == 0 and md.frequency[2] == 0 and tab.cycles[1] < 1e-6 and tab.cycles[2] < 1e-6,
  "the rigid-body modes come first, as Nastran's (4.4e-8 and 2.7e-7 Hz)")
for i = 3, 8 do
  t:near(md.frequency[i], tab.cycles[i], 5e-3 * tab.cycles[i], ("elastic mode %d: %.4g Hz"):format(i, tab.cycles[i]))
end
-- ACSID 2 turns x and z: the model is built in the aerodynamic axes, the
-- flow along its x axis from the wing's leading edge.
local boxes = m:boxes()
t:ok(#boxes == 228 and m:node("g7")[1] < 0 and m:node("g12")[1] > 0,
  "228 boxes; the model in ACSID axes (x aft: the forward grid 7 at negative x)")
-- PK with the two rigid-body modes, against the f06's Mach 0.2 summaries
-- (30 to 450 m/s at sea level; the f06 comes from the deck with its second
-- FLUTTER card, 502, selected). Nastran's LMODES 10 takes 8 modes and 2
-- residual vectors (41.2 and 56.6 Hz: not eigenmodes, which ttail has
-- not), so points 9 and 10 are not compared.
local blocks = {}
for _, b in ipairs(f06) do if b.mach == 0.2 then blocks[b.mode] = b end end
t:ok(#blocks == 10 and #blocks[3].V == 30, "the f06: 10 PK points of 30 speeds at Mach 0.2")
local r = assert(m:flutter { method = "dlm", solver = "pk", rho = 1.225, mach = 0.2, V = blocks[3].V, nmodes = 10,
  sym = "symmetric", kref = m:flutter_defaults().kref })
for p = 3, 8 do
  local b, c = blocks[p], r.curves[p]
  local wv, wf = 0, 0
  for j = 1, #b.V do
    wv = math.max(wv, math.abs(c.V[j] / b.V[j] - 1))
    wf = math.max(wf, math.abs(c.f[j] / b.f[j] - 1))
  end
  t:ok(wv < 0.01 and wf < 0.01, ("PK point %d (%.2f Hz): every speed within 1 %% in V and f (f %.2f %%)"):format(
    p, b.f[1], 100 * wf))
end
-- the short-period root (Nastran's point 2, ttail's first curve) while it
-- is complex, below 300 m/s
local b, c = blocks[2], r.curves[1]
local wf = 0
for j = 1, #b.V do if b.V[j] < 300 then wf = math.max(wf, math.abs(c.f[j] / b.f[j] - 1)) end end
t:ok(wf < 0.01, ("the rigid-body short-period root below 300 m/s within 1 %% in f (%.2f %%)"):format(100 * wf))
-- the rigid-body roots at every speed. Nastran's point 1 is the free-free
-- model's zero root (real, |g| < 0.001 at every speed); ttail's second
-- curve is the same root now that the deck's Q table holds k = 0 (before,
-- Q_R extrapolated from MKAERO's 0.001 and 0.05 split the double zero
-- root into +-0.2 1/s at 146 m/s, and the stable half turned into a
-- spurious flutter at 392 m/s).
local zero, zf = 0, true
for j = 1, #blocks[1].V - 1 do
  zero = math.max(zero, math.abs(r.curves[2].g[j]), math.abs(blocks[1].g[j]))
  zf = zf and r.curves[2].f[j] == 0 and blocks[1].f[j] < 1e-6
end
t:ok(zf and zero < 1e-3, ("point 1: the zero root, real up to 435.5 m/s, |g| < 0.001 in both (%.1e); at 450 "
  .. "m/s Nastran's is a slow oscillation of 0.012 Hz"):format(zero))
-- Nastran's point 2, the short period, turns real at 348.6 m/s (where
-- Nastran's point 2 follows the other zero root and ttail's curve 1 the
-- fast subsidence root: both real, f = 0); between 300 m/s and the split,
-- where the root is near critical damping, f differs by 1.5 % (305 m/s),
-- 4.0 % (320) and 13 % (334).
local real = true
for j = 1, #blocks[2].V do
  if blocks[2].V[j] >= 348 and blocks[2].V[j] < 449 then
    real = real and blocks[2].f[j] < 1e-6 and r.curves[1].f[j] == 0
  end
end
t:ok(real, "point 2: real in both from 348.6 m/s to 435.5 m/s")
-- the one flutter crossing: point 4 (3.7 Hz) at 393 m/s, as Nastran's
local nV, nf
do
  local b4 = blocks[4]
  for j = 1, #b4.V - 1 do
    if b4.g[j] < 0 and b4.g[j + 1] >= 0 then
      local s0 = b4.g[j] / (b4.g[j] - b4.g[j + 1])
      nV, nf = b4.V[j] + s0 * (b4.V[j + 1] - b4.V[j]), b4.f[j] + s0 * (b4.f[j + 1] - b4.f[j])
    end
  end
end
t:ok(#r.points == 1 and r.points[1].mode == 4 and math.abs(r.points[1].speed / nV - 1) < 0.01
  and math.abs(r.points[1].frequency / nf - 1) < 0.01,
  ("one crossing, point 4 at %.2f m/s and %.3f Hz (Nastran %.2f m/s, %.3f Hz, g interpolated)"):format(
  r.points[1].speed, r.points[1].frequency, nV, nf))
-- compare_f06 takes the summaries of the result's Mach number only
local cmp = ttail.compare_f06(m, dir .. "bah_plane.f06", r)
t:ok(#cmp.flutter == 300 and #cmp.modes == 8, "compare_f06: the 10 points of Mach 0.2 at 30 speeds, 8 modes")
t:done()
