-- pyNastran's 0012_flutter (tests/data/2_mode_flutter: a flat plate of 84
-- CQUAD4 with PSHELL and MAT1, rigid through an RBE2 to a grid on two
-- CELAS2 springs, plunge and pitch; CAERO1 of 100 boxes on SPLINE1; PKNL
-- at Mach 0.5 along a line of densities and speeds) read, against the f06
-- MSC Nastran printed for it.
local t = require("ttail.tap").new()
local dir = ttail.srcdir .. "/tests/data/2_mode_flutter/"
local warnings = {}
local m = ttail.read_bdf(dir .. "0012_flutter.bdf", { warn = function(w) warnings[#warnings + 1] = w end })
local joined = table.concat(warnings, "\n")
t:ok(joined:find("1 AEROS card not used", 1, true) and joined:find("1 MDLPRM card not used", 1, true),
  "AEROS (static aeroelasticity) and MDLPRM named as unused", joined)
local f06 = assert(ttail.read_f06(dir .. "0012_flutter.f06"))
local tab = f06.eigenvalues[1]
local md = m:modes { n = 2 }
for i = 1, 2 do
  t:near(md.frequency[i], tab.cycles[i], 0.01, ("mode %d: %.4f Hz (Nastran %.4f) within 1 %%"):format(
    i, md.frequency[i], tab.cycles[i]))
end
-- PKNL: the deck's 93 points (density i, Mach i, speed i) are one set of
-- flutter defaults for solver "pknl" at Mach 0.5, in Nastran's row order.
local d, nsets = m:flutter_defaults(1)
t:ok(nsets == 1 and d.solver == "pknl" and d.mach == 0.5 and #d.V == #f06[1].rows and #d.rho == #d.V
  and d.nmodes == 2, ("PKNL: one set of %d paired (density, speed) points at Mach 0.5, as Nastran's %d rows; "
  .. "2 modes (EIGRL ND 20 finds 2)"):format(#d.V, #f06[1].rows))
local r = assert(m:flutter(d))
local same = r.solver == "pknl" and #r.curves[1].V == #d.V
for i, row in ipairs(f06[1].rows) do
  same = same and math.abs(row.density / r.curves[1].rho[i] - 1) < 1e-4
    and math.abs(math.abs(row.velocity) / r.curves[1].V[i] - 1) < 1e-5
end
t:ok(same, "every point of the result has the density and speed of Nastran's row")
-- Each of Nastran's two roots against the nearer of ttail's at that point.
-- Not yet the acceptance of issue 24 (2 %): at low density (ratio up to
-- 0.1) f is within 1 % and g within 0.01 (measured 0.60 % and 0.0059);
-- towards the coalescence (density 0.33, row 53) the roots differ by 3.4 % in
-- f. The Q interpolation is not the cause: Q computed at 26 k around the
-- roots, linear or spline, moves these by less than 0.1 %; the pitch
-- mode's aerodynamic damping at Mach 0.5 is (ttail-methods(7) 6.13).
local wf, wg, rows = 0, 0, 0
for i = 1, #d.V do
  for p = 1, 2 do
    local row = f06[p].rows[i]
    if row.density <= 0.1 then
      local best, bf, bg = math.huge
      for q = 1, 2 do
        local c = r.curves[q]
        local e = math.abs(c.f[i] / row.frequency - 1) + math.abs(c.g[i] - row.damping)
        if e < best then best, bf, bg = e, c.f[i], c.g[i] end
      end
      rows = rows + 1
      wf = math.max(wf, math.abs(bf / row.frequency - 1))
      wg = math.max(wg, math.abs(bg - row.damping))
    end
  end
end
t:ok(rows == 62 and wf < 0.01 and wg < 0.01,
  ("density ratio up to 0.1 (%d roots): f within 1 %% (%.2f %%), g within 0.01 (%.4f)"):format(rows, 100 * wf, wg))
-- the crossing: Nastran's by linear interpolation of g between rows 57 and
-- 58 (density 0.4068, 149.29 m/s); ttail's refined between its points
local cmp = ttail.compare_f06(m, dir .. "0012_flutter.f06", r)
local pt = r.points[1]
t:ok(#r.points == 1 and pt.kind == "flutter" and pt.converged and math.abs(pt.speed / 149.29 - 1) < 0.01
  and math.abs(pt.rho / 0.40678 - 1) < 0.04 and math.abs(cmp.crossing.V / 149.2903 - 1) < 1e-5,
  ("PKNL crossing at %.2f m/s, density %.4f (Nastran 149.29, 0.4068: %.2f %%, %.2f %%)"):format(pt.speed, pt.rho,
  100 * (pt.speed / 149.29 - 1), 100 * (pt.rho / 0.40678 - 1)))
t:ok(#cmp.flutter == 2 * #d.V and cmp.flutter[1].tV == r.curves[1].V[1] and cmp.flutter[1].tf == r.curves[1].f[1],
  "compare_f06: PKNL's rows point by point against ttail's entries")
-- the f06 writer prints each point's density
local path = os.tmpname()
assert(r:write(path, "f06"))
local back = assert(ttail.read_f06(path))
os.remove(path)
t:ok(back[1].method == "PKNL" and #back[1].rows == #d.V and math.abs(back[1].rows[40].density / d.rho[40] - 1) < 1e-5
  and math.abs(back[1].rows[40].velocity / d.V[40] - 1) < 1e-5,
  "r:write f06: METHOD = PKNL, each row with its point's density and speed")

-- SPLINE1 as the infinite plate spline over the plate's 116 grids (the
-- deck's set, which moves rigidly with grid 117, so the reader attaches the
-- panel to 117): at every box's control and load point the spline gives
-- 117's rigid normal displacement and slopes.
local set = { "ips0012" }
for g = 1, 116 do set[#set + 1] = "g" .. g end
m:plate_spline(set)
local md2 = m:modes { n = 2 }
local wu, wt = 0, 0
for j = 1, 2 do
  for _, b in ipairs(m:boxes()) do
    for _, p in ipairs { b.control, b.load } do
      local ur, tr = md2:shape(j, p, "g117")
      local us, ts = md2:shape(j, p, "ips0012")
      wu = math.max(wu, math.abs(us[3] - ur[3]))
      wt = math.max(wt, math.abs(ts[1] - tr[1]), math.abs(ts[2] - tr[2]))
    end
  end
end
t:ok(wu < 1e-9 and wt < 1e-9, ("0012's 100 boxes: the plate spline over grids 1-116 is the rigid motion (%.1e, %.1e)"):format(wu, wt))
t:done()
