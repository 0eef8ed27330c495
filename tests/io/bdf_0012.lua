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
-- PKNL: point i of the sweep is density i, Mach i, speed i, each a set of
-- flutter defaults of one speed, in the order of Nastran's summary rows.
local first, nsets = m:flutter_defaults(1)
t:ok(nsets == #f06[1].rows and first.mach == 0.5 and #first.V == 1 and first.nmodes == 2,
  ("PKNL: %d sets of one density and speed at Mach 0.5, as Nastran's %d rows; 2 modes (EIGRL ND 20 finds 2)"):format(
    nsets, #f06[1].rows))
-- Each of Nastran's two roots against the nearer of ttail's (each point is
-- solved on its own, so ttail's curves are not tracked along the sweep).
-- Not yet the acceptance of issue 24 (2 %): at low density (ratio up to
-- 0.1) f is within 1 % and g within 0.01 (measured 0.60 % and 0.0059);
-- towards the coalescence (ratio 0.3, row 53) the roots differ by 3.4 % in
-- f and 0.03 in g, and ttail's crossing comes at a lower density.
local wf, wg, rows, same = 0, 0, 0, true
for i = 1, nsets do
  local d = m:flutter_defaults(i)
  local r = assert(m:flutter(d))
  for p = 1, 2 do
    local row = f06[p].rows[i]
    same = same and math.abs(row.density / d.rho - 1) < 1e-4 and math.abs(math.abs(row.velocity) / d.V[1] - 1) < 1e-5
    if d.rho <= 0.1 then
      local best, bf, bg = math.huge
      for q = 1, 2 do
        local c = r.curves[q]
        local e = math.abs(c.f[1] / row.frequency - 1) + math.abs(c.g[1] - row.damping)
        if e < best then best, bf, bg = e, c.f[1], c.g[1] end
      end
      rows = rows + 1
      wf = math.max(wf, math.abs(bf / row.frequency - 1))
      wg = math.max(wg, math.abs(bg - row.damping))
    end
  end
end
t:ok(same, "every set has the density and speed of Nastran's row")
t:ok(rows == 62 and wf < 0.01 and wg < 0.01,
  ("density ratio up to 0.1 (%d roots): f within 1 %% (%.2f %%), g within 0.01 (%.4f)"):format(rows, 100 * wf, wg))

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
