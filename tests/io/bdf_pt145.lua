-- MSC's test problem PT145 (tests/data/pt145.bdf: a 15-degree swept wing of
-- CBARs with CMASS2 torsional inertias, grids in a rotated CORD2R with
-- their displacements in it, SPLINE2 in that system, KE flutter at Mach
-- 0.45 in in-lbf-s units) read and solved, against the f06 MSC Nastran
-- printed for it (tests/data/pt145.f06).
local t = require("ttail.tap").new()
local data = ttail.srcdir .. "/tests/data/"
local warnings = {}
local m = ttail.read_bdf(data .. "pt145.bdf", { warn = function(w) warnings[#warnings + 1] = w end })
local f06 = assert(ttail.read_f06(data .. "pt145.f06"))

-- the unused PARAMs by name, and the slinch mass unit said
local joined = table.concat(warnings, "\n")
t:ok(joined:find("1 PARAM GUSTAERO card not used", 1, true) and joined:find("1 PARAM POST card not used", 1, true),
  "the PARAMs ttail does not use are named", joined)
t:ok(joined:find("the mass unit is taken as RHOREF = 1.145e-07", 1, true), "the mass unit of the slinch deck is said", joined)

-- Every mode of the 30-DOF model against Nastran's table (before residual
-- vectors: the eigenvalues of the whole model).
local modes = f06.eigenvalues[1]
t:ok(modes and #modes.cycles == 30 and modes.title:find("BEFORE AUGMENTATION", 1, true),
  "the f06's first eigenvalue table: 30 modes")
local md = m:modes { n = 30 }
for i = 1, 30 do
  t:near(md.frequency[i], modes.cycles[i], 5e-3 * modes.cycles[i], ("mode %d: %.2f Hz"):format(i, modes.cycles[i]))
end
t:ok(#f06.modes.cycles == 3, "the flutter analysis used 3 modes (PARAM LMODES)")

-- The KE summary, point by point. ttail's deck defaults compute Q at every
-- KFREQ; Nastran interpolates it from the MKAERO1 reduced frequencies
-- (0.001, 0.1, 0.2) and extrapolates beyond 0.2. Within that range the
-- two agree closely; the whole summary is reproduced by Nastran's own
-- tabulation: Q linear in k through k = 0.1 and 0.2.
local d = m:flutter_defaults()
t:ok(d.solver == "ke" and d.mach == 0.45 and d.nmodes == 3 and math.abs(d.rho - 0.967) < 1e-12,
  "FLUTTER KE: density ratio 0.967 (of RHOREF, the mass unit), Mach 0.45, LMODES 3")
local r = assert(m:flutter(d))

local function at(c, key, k)
  for i = 1, #c.k - 1 do
    local a, b = c.k[i], c.k[i + 1]
    if (k - a) * (k - b) <= 0 then return c[key][i] + (k - a) / (b - a) * (c[key][i + 1] - c[key][i]) end
  end
end

local function summary(res, kmax, what)
  local worst = { V = 0, g = 0, f = 0 }
  local n = 0
  for i, b in ipairs(f06) do
    for j = 1, #b.k do
      local k = b.k[j]
      if k <= kmax + 1e-9 then
        local c = res.curves[i]
        local V, g, f = at(c, "V", k), at(c, "g", k), at(c, "f", k)
        if V then
          worst.V = math.max(worst.V, math.abs(V / b.V[j] - 1))
          worst.g = math.max(worst.g, math.abs(g - b.g[j]))
          worst.f = math.max(worst.f, math.abs(f / b.f[j] - 1))
          n = n + 1
        end
      end
    end
  end
  local note = ("%d points: V %.2f %%, g %.4f, f %.2f %%"):format(n, 100 * worst.V, worst.g, 100 * worst.f)
  t:ok(worst.V < 0.01 and worst.g < 0.005 and worst.f < 0.01, what .. " (" .. note .. ")")
  return n
end

t:ok(#f06 == 3 and #f06[1].k == 9, "three FLUTTER SUMMARY points of nine KFREQ each")
t:ok(summary(r, 0.2, "the deck's defaults: every point with k within MKAERO1 (V 1 %, g 0.005, f 1 %)") == 18,
  "18 points with k <= 0.2")

local qm = m:modes { n = 3 }
local w = {}
for i = 1, 3 do w[i] = 2 * math.pi * qm.frequency[i] end
local q1 = m:gaf { method = "dlm", k = 0.1, nmodes = 3, mach = 0.45 }
local q2 = m:gaf { method = "dlm", k = 0.2, nmodes = 3, mach = 0.45 }
local rn = assert(ttail.flutter { M = ttail.matrix { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } },
  K = ttail.matrix { { w[1] ^ 2, 0, 0 }, { 0, w[2] ^ 2, 0 }, { 0, 0, w[3] ^ 2 } }, bref = m.bref, rho = d.rho,
  solver = "ke", V = d.V, kref = d.kref, Q = function(k) return q2 + ((k - 0.2) / 0.1) * (q2 - q1) end })
t:ok(summary(rn, 1, "Nastran's tabulation: every point of the summary (V 1 %, g 0.005, f 1 %)") == 27, "27 points")

-- The crossing: Nastran's summary puts it between k = 0.1429 and 0.1667 of
-- point 2, at 6004 in/s and 140.1 Hz by linear interpolation of g.
local b = f06[2]
local s = b.g[4] / (b.g[4] - b.g[5])
local Vn, fn = b.V[4] + s * (b.V[5] - b.V[4]), b.f[4] + s * (b.f[5] - b.f[4])
t:near(Vn, 6004, 1, "Nastran's crossing: 6004 in/s")
t:ok(r.mode == 2 and r.k > 0.1429 and r.k < 0.1667, "ttail's crossing: mode 2, k between 0.1429 and 0.1667",
  ("mode %s, k %s"):format(tostring(r.mode), tostring(r.k)))
t:near(r.speed, Vn, 0.01 * Vn, ("flutter speed %.1f in/s within 1 %% of Nastran's %.1f"):format(r.speed, Vn))
t:near(r.frequency, fn, 0.01 * fn, ("flutter frequency %.2f Hz within 1 %% of Nastran's %.2f"):format(r.frequency, fn))

-- ttail.compare_f06: the same numbers side by side, and the REPL's form
local cmp = ttail.compare_f06(m, data .. "pt145.f06", r)
t:ok(#cmp.modes == 30 and math.abs(cmp.modes[3].diff) < 1e-3 and cmp.modes[3].nastran == modes.cycles[3],
  "compare_f06: 30 modes with their differences in %")
local row = cmp.flutter[13]
t:ok(#cmp.flutter == 27 and row.point == 2 and row.k == 0.1429 and row.V == f06[2].V[4]
  and math.abs(row.tg - at(r.curves[2], "g", 0.1429)) < 1e-12, "compare_f06: every summary point, ttail's at Nastran's k")
t:near(cmp.crossing.V, Vn, 1e-9, "compare_f06: Nastran's crossing as the test interpolates it")
t:ok(cmp.text:find("flutter: ttail 6022.21 at 139.53 Hz, mode 2; Nastran 6004.21 at 140.12 Hz, point 2", 1, true),
  "compare_f06: the text ends with both crossings", cmp.text:sub(-140))
local commands = require("ttail.commands")
rawset(_G, "m", m)
t:raises(function() commands.run(commands.find("compare"), "f07") end, "compare: the argument is f06 FILE %(got 'f07'%)",
  "compare: a wrong argument named")
t:raises(function() ttail.compare_f06(m, data .. "none.f06") end, "ttail.compare_f06: .*none.f06", "compare_f06: a missing file")
t:done()
