-- m:statespace: the discrete-time coupled system E x(n+1) = A x(n), its
-- sizes and time step, the file it writes, and bad input named in errors
-- (wake shorter than two chords, intersecting surfaces, unknown options).
local t = require("ttail.tap").new()

local g = ttail.case("goland", { nchord = 4, nspan = 4 })
local ss = g:statespace{ V = 100, rho = 1.02, nmodes = 3, wake = 4 }
-- 4 x 4 bound rings; a wake of 4 chords in rows of 1.8288/4 m: 16 rows x 4 strips
local K, Kw, n = 16, 16 * 4, 3
t:ok(ss.ngamma == K and ss.nwake == Kw and ss.nprevious == K and ss.nmodes == n,
  "sizes: bound, wake, previous circulation, modes", ss.ngamma, ss.nwake, ss.nprevious, ss.nmodes)
t:ok(ss.nstates == 2 * K + Kw + 3 * n and ss.E.rows == ss.nstates and ss.A.cols == ss.nstates,
  "E and A are nstates square", ss.nstates)
t:near(ss.dt, 1.8288 / 4 / 100, 1e-12, "time step = box chord / V (CFL 1)")
t:ok(ss.blocks.gamma == 1 and ss.blocks.wake == K + 1 and ss.blocks.xi == 2 * K + Kw + 1,
  "block offsets")
-- wake delay line: row 1 takes the trailing-edge ring, later rows the row ahead
local w1 = ss.blocks.wake
local te = 3 * 4 + 1           -- trailing ring of strip 1 (row 4, strip 1)
t:ok(ss.A:get(w1, te) == 1 and ss.E:get(w1, w1) == 1 and ss.A:get(w1 + 4, w1) == 1,
  "wake rows: a delay line")
-- Newmark rows: xi(n+1) - dt^2/4 xidd(n+1) = xi + dt xid + dt^2/4 xidd
local x1 = ss.blocks.xi
t:near(ss.E:get(x1, ss.blocks.xiddot), -ss.dt ^ 2 / 4, 1e-12, "Newmark (trapezoidal) displacement row")
t:near(ss.A:get(x1, ss.blocks.xidot), ss.dt, 1e-12, "Newmark displacement row, velocity term")
t:ok(tostring(ss):find("states", 1, true), "tostring", tostring(ss))
local path = os.tmpname()
t:ok(ss:write(path), "write")
local f = io.open(path)
local text = f:read("a")
f:close()
os.remove(path)
local hdr = text:match("%%%%MatrixMarket matrix coordinate real general\n%% E\n(%d+ %d+ %d+)")
t:ok(hdr and hdr:match("^" .. ss.nstates .. " " .. ss.nstates), "written file: Matrix Market E block", hdr)
t:ok(text:find("\n% A\n", 1, true), "written file: A block")
local ss1 = g:statespace{ V = 100, rho = 1.02, nmodes = 3, wake = 4, order = 1 }
t:ok(ss1.nstates == K + Kw + 3 * n and ss1.nprevious == 0, "first-order dGamma/dt: no previous-circulation block")

-- bad input
t:raises(function() g:statespace{ V = 100, wake = 1.5 } end, "shorter than two chords", "wake under two chords")
t:raises(function() g:flutter{ method = "uvlm", V = { 100, 110 }, wake = 1 } end, "shorter than two chords",
  "flutter: wake under two chords")
t:raises(function() g:statespace{ V = 100, convection = "exact" } end, "discrete%-time", "statespace is discrete")
t:raises(function() g:statespace{ V = 100, bogus = 1 } end, "m:statespace: unknown option 'bogus'", "unknown option")
t:raises(function() g:flutter{ method = "uvlm", V = { 100 }, kref = { 0.1 } } end,
  "m:flutter: option 'kref' does not apply to the UVLM",
  "DLM-only option named")
t:raises(function() g:flutter{ method = "uvlm", V = { 100 }, mach = 0.5 } end, "m:flutter: option 'mach': the UVLM is incompressible", "mach rejected")
t:raises(function() g:statespace{ rho = 1 } end, "'V'", "V is required")
local rs = g:flutter{ method = "uvlm", V = { 120, 110, 120 }, rho = 1.225 }
t:ok(#rs.curves[1].V == 2 and rs.curves[1].V[1] == 110 and rs.curves[1].V[2] == 120,
  "speeds are sorted and repeats dropped, as for the DLM methods")
t:raises(function() g:flutter{ method = "uvlm", V = {} } end, "m:flutter: option 'V': empty speed list", "empty speed list named")

local x = ttail.model{ name = "crossing", bref = 1 }
x:surface{ "wing", le = { { 0, -3, 1 }, { 0, 3, 1 } }, chord = { 2, 2 }, nspan = 6, nchord = 4 }
x:surface{ "fin", le = { { 0, 0, 0 }, { 0, 0, 3 } }, chord = { 2, 2 }, nspan = 3, nchord = 4 }
t:raises(function() x:statespace{ V = 50 } end, "surfaces 'wing' and 'fin' intersect",
  "intersecting surfaces named")
t:done()
