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
-- compare_f06 takes the summaries of the result's Mach number only
local cmp = ttail.compare_f06(m, dir .. "bah_plane.f06", r)
t:ok(#cmp.flutter == 300 and #cmp.modes == 8, "compare_f06: the 10 points of Mach 0.2 at 30 speeds, 8 modes")
t:done()
