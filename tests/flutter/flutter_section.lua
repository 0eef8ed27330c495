-- The Hodges & Pierce typical section with Theodorsen aerodynamics built in
-- Lua (Theodorsen typical section): every solver must find U_F/(b omega_theta) = 2.1839,
-- omega_F/omega_theta = 0.6490 within 0.5 %; the result object, its files
-- and the errors for bad input.
local t = require("ttail.tap").new()

-- a = -1/5, x_theta = e - a = 0.1, mu = 20, r^2 = 6/25, sigma = 2/5;
-- b = rho = omega_theta = 1; coordinates (h/b, theta)
local a, xt, mu, r2, sigma = -0.2, 0.1, 20, 0.24, 0.4
local m = mu * math.pi
local M = ttail.matrix{ { m, m * xt }, { m * xt, m * r2 } }
local K = ttail.matrix{ { m * sigma ^ 2, 0 }, { 0, m * r2 } }

local function cmul(x, y) return { x[1] * y[1] - x[2] * y[2], x[1] * y[2] + x[2] * y[1] } end
local function cadd(x, y) return { x[1] + y[1], x[2] + y[2] } end
local function cs(s, x) return { s * x[1], s * x[2] } end

--- Q(k) per unit dynamic pressure: rows -L b and M_ea (h down, theta nose up).
local ncalls = 0
local function Q(k)
  ncalls = ncalls + 1
  local C = { ttail.theodorsen(k) }
  local ik = { 0, k }
  local w = { 1, k * (0.5 - a) }                  -- 1 + ik(1/2 - a)
  local p2, p4 = 2 * math.pi, 4 * math.pi
  local q11 = cadd({ p2 * k * k, 0 }, cs(-p4, cmul(C, ik)))
  local q12 = cs(-1, cadd({ p2 * a * k * k, p2 * k }, cs(p4, cmul(C, w))))
  local q21 = cadd({ -p2 * a * k * k, 0 }, cs(p4 * (a + 0.5), cmul(C, ik)))
  local q22 = cadd({ p2 * (0.125 + a * a) * k * k, -p2 * k * (0.5 - a) }, cs(p4 * (a + 0.5), cmul(C, w)))
  return ttail.cmatrix{ { q11, q12 }, { q21, q22 } }
end

-- Theodorsen's function against the mpmath table of the reference data
local csv = (os.getenv("top_srcdir") or ".") .. "/../shared/validation/reference/theodorsen_function.csv"
local fh = io.open(csv)
if fh then
  local n, worst = 0, 0
  for line in fh:lines() do
    local k, F, G = line:match("^([%d.eE+-]+),([%d.eE+-]+),([%d.eE+-]+)")
    if k then
      local re, im = ttail.theodorsen(tonumber(k))
      worst = math.max(worst, math.abs(re - tonumber(F)), math.abs(im - tonumber(G)))
      n = n + 1
    end
  end
  fh:close()
  t:ok(n >= 10 and worst < 2e-6, ("theodorsen(k) matches %d reference values to 6 digits"):format(n), worst)
else
  t:skip("theodorsen(k) against the reference table", csv .. " not found")
end
local c0r, c0i = ttail.theodorsen(0)
t:ok(c0r == 1 and c0i == 0, "C(0) = 1")

local kref = { 0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0 }
local V = { from = 0.5, to = 3.45, step = 0.05 }

local results = {}
for _, solver in ipairs{ "pk", "pkb", "k", "ke", "g" } do
  local r = ttail.flutter{ M = M, K = K, Q = Q, bref = 1, rho = 1, V = V, solver = solver,
                           kref = kref, interp = "spline" }
  results[solver] = r
  t:ok(r ~= nil and r.speed ~= nil, solver .. ": flutter found")
  if r and r.speed then
    t:near(r.speed, 2.1839, 0.005, solver .. ": U_F/(b omega_theta)")
    t:near(2 * math.pi * r.frequency, 0.6490, 0.005, solver .. ": omega_F/omega_theta")
    t:near(r.k, 0.2972, 0.005, solver .. ": k_F")
    t:ok(r.mode == 2, solver .. ": the pitch-dominated mode flutters", r.mode)
  end
  -- static divergence, K_theta = q 4 pi b^2 (a + 1/2): U_D = 2 sqrt 2
  local div
  for _, p in ipairs(r.points) do if p.kind == "divergence" then div = p end end
  t:ok(div ~= nil, solver .. ": divergence found")
  if div then t:near(div.speed, 2 * math.sqrt(2), 1e-3, solver .. ": divergence speed 2 sqrt 2") end
end

-- exact = true calls Q directly
ncalls = 0
local rx = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, exact = true }
t:near(rx.speed, 2.1839, 0.005, "pk exact: U_F")
t:ok(ncalls > #kref, "exact: Q called during the solve", ncalls)
-- a table of {k=, Q=}, linear interpolation (the default)
local tab = {}
for i, k in ipairs(kref) do tab[i] = { k = k, Q = Q(k) } end
local rt = ttail.flutter{ M = M, K = K, Q = tab, rho = 1, V = V }
t:near(rt.speed, 2.1839, 0.005, "pk, Q from a table, linear: U_F")

-- points, curves, divergence (K_theta = q 4 pi b^2 (a + 1/2): U_D = 2 sqrt 2)
local r = results.pk
local div
for _, p in ipairs(r.points) do if p.kind == "divergence" then div = p end end
t:ok(div ~= nil, "pk: divergence point found")
if div then t:near(div.speed, 2 * math.sqrt(2), 1e-3, "pk: divergence speed 2 sqrt 2") end
for _, p in ipairs(r.points) do t:ok(p.converged, ("pk: point at %.4f converged"):format(p.speed)) end
t:ok(#r.curves == 2 and #r.curves[1].V == 60 and #r.curves[1].g == 60, "pk: two curves of 60 speeds")
t:ok(r.curves == r.curves, "curves are cached")
local re, im, vec = r:eigen(2, 10)
t:ok(type(re) == "number" and vec.rows == 2, "r:eigen returns the root and the vector")
t:ok(results.k.nV == 200, "k: curves over the k sweep")

-- print(r): the crossings and a V-g-f table
local s = tostring(r)
t:ok(s:find("solver pk", 1, true) and s:find("flutter") and s:find("divergence"), "print(r) names the crossings", s)
t:ok(s:find("2.1839", 1, true) ~= nil, "print(r) shows the flutter speed", s)

-- f06 round trip, PKNL and KE layouts
local tmp = os.tmpname()
for _, solver in ipairs{ "pk", "ke" } do
  local rr = results[solver]
  t:ok(rr:write(tmp, "f06") == tmp, solver .. ": f06 written")
  local blocks = ttail.read_f06(tmp)
  t:ok(#blocks == rr.nmodes, solver .. ": one block per mode", #blocks)
  local worst = 0
  for mode, b in ipairs(blocks) do
    local c = rr.curves[mode]
    local j = 0
    for i = 1, rr.nV do
      if c.V[i] == c.V[i] and c.g[i] == c.g[i] then
        j = j + 1
        local row = b.rows[j]
        for _, pair in ipairs{ { row.velocity, c.V[i] }, { row.frequency, c.f[i] } } do
          worst = math.max(worst, math.abs(pair[1] - pair[2]) / math.abs(pair[2]))
        end
        worst = math.max(worst, math.abs(row.damping - c.g[i]) / math.max(math.abs(c.g[i]), 1e-3))
        worst = math.max(worst, math.abs(row.kfreq - c.k[i]) / 1e-1)
      end
    end
    t:ok(j == #b.rows and b.mode == mode, ("%s: block %d has every row"):format(solver, mode))
  end
  t:ok(worst < 1e-3, solver .. ": f06 parses back to the same numbers (printed precision)", worst)
  t:ok(blocks[1].method == (solver == "pk" and "PKNL" or "KE"), solver .. ": f06 method")
end
-- Pages: every mode block starts a page, a block of more than 50 rows goes
-- on over pages that repeat its headers (read back as one block), the page
-- numbers count up, and the K method prints METHOD = K.
do
  local rk = results.k
  t:ok(rk:write(tmp, "f06") == tmp, "k: f06 written")
  local fh = assert(io.open(tmp))
  local text = fh:read("a")
  fh:close()
  local numbers, kheads = {}, 0
  for line in text:gmatch("[^\n]*") do
    local n = line:match("^1 .* PAGE +(%d+)$")
    if n then numbers[#numbers + 1] = tonumber(n) end
    if line:find("METHOD = K$") then kheads = kheads + 1 end
  end
  local blocks, want = ttail.read_f06(tmp), 0
  for _, b in ipairs(blocks) do want = want + math.max(1, math.ceil(#b.rows / 50)) end
  local counted = #numbers == want
  for i, n in ipairs(numbers) do counted = counted and n == i end
  t:ok(#blocks == rk.nmodes and want > rk.nmodes, "k: long blocks go on over pages and read back as one each")
  t:ok(counted and kheads == want, ("k: %d pages numbered 1 to %d, each headed METHOD = K"):format(want, want))
end
-- the reader takes Nastran's own layouts (rows as in
-- public MSC Nastran files): PKNL with p in rad/s, KE with i V / sqrt(1 + i g)
local nas = os.tmpname()
local fw = io.open(nas, "w")
fw:write([[
1    MSC.NASTRAN JOB                                                                                            SUBCASE 1
                                    FLUTTER  SUMMARY
        CONFIGURATION = AEROSG2D     XY-SYMMETRY = ASYMMETRIC     XZ-SYMMETRY = ASYMMETRIC
   POINT =    2     METHOD = PKNL


KFREQ   1./KFREQ    DENSITY    MACH NO.   VELOCITY    DAMPING    FREQUENCY    COMPLEX   EIGENVALUE
0.2167  4.61383E+00 1.79037E-02 5.00000E-01 1.52383E+02 -5.20488E-03 1.05129E+01 -1.71903E-01 6.60547E+01

                                    FLUTTER  SUMMARY
        CONFIGURATION = AEROSG2D     XY-SYMMETRY = ASYMMETRIC     XZ-SYMMETRY = ASYMMETRIC
   POINT =    2     MACH NUMBER =  0.4500     DENSITY RATIO =  9.6700E-01     METHOD = KE


KFREQ   1./KFREQ   VELOCITY   DAMPING   FREQUENCY   COMPLEX   EIGENVALUE
0.1000 1.0000000E+01 6.4385398E+03 1.3658872E-01 9.8978600E+01 4.3466290E+02 6.3940982E+03
]])
fw:close()
local nb = ttail.read_f06(nas)
os.remove(nas)
t:ok(#nb == 2 and nb[1].method == "PKNL" and nb[2].method == "KE" and nb[1].mode == 2, "read_f06: Nastran blocks")
local row = nb[1].rows[1]
t:near(row.damping, 2 * row.re / row.im, 1e-5, "read_f06: PKNL damping = 2 Re p / Im p")
t:near(row.frequency, row.im / (2 * math.pi), 1e-5, "read_f06: PKNL frequency = Im p / 2 pi")
local ke = nb[2].rows[1]
t:near(nb[2].mach, 0.45, 1e-12, "read_f06: KE Mach from the POINT line")
-- i V / sqrt(1 + i g): modulus V / (1 + g^2)^(1/4)
t:near(math.sqrt(ke.re ^ 2 + ke.im ^ 2), ke.velocity / (1 + ke.damping ^ 2) ^ 0.25, 1e-6,
  "read_f06: KE eigenvalue i V / sqrt(1 + i g)")
local ph = 0.5 * math.atan(ke.damping, 1)
local md = ke.velocity / (1 + ke.damping ^ 2) ^ 0.25
t:near(ke.re, md * math.sin(ph), 1e-6, "KE eigenvalue: real part as ttail writes it")
t:near(ke.im, md * math.cos(ph), 1e-6, "KE eigenvalue: imaginary part as ttail writes it")

-- csv at full precision
t:ok(r:write(tmp, "csv") == tmp, "csv written")
local f = io.open(tmp)
local n, back = 0, nil
for line in f:lines() do
  local mode, idx, v, g = line:match("^(%d+),(%d+),([^,]+),([^,]+)")
  if mode == "2" and idx == "7" then back = { tonumber(v), tonumber(g) } end
  if mode then n = n + 1 end
end
f:close()
os.remove(tmp)
t:ok(n == 120, "csv: one line per mode and speed", n)
t:ok(back and back[1] == r.curves[2].V[7] and back[2] == r.curves[2].g[7], "csv: full precision")

-- damping moves the flutter speed up; structural and viscous agree closely
local rd = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, kref = kref, interp = "spline",
                          damping = { zeta = { 0.02, 0.02 } } }
local rs = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, kref = kref, interp = "spline",
                          damping = { g = { 0.04 } }, damping_as = "structural" }
t:ok(rd.speed > r.speed, "viscous damping raises the flutter speed", rd.speed)
t:near(rs.speed, rd.speed, 0.02, "structural g = 2 zeta close to viscous zeta")
local rk = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, kref = kref, interp = "spline",
                          damping = { g = { 0.04 } }, damping_as = "structural", solver = "k" }
t:near(rk.speed, rs.speed, 0.005, "k and pk agree with structural damping")
local rr = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V, kref = kref, damping = { alpha = 0, beta = 0 } }
t:near(rr.speed, rt.speed, 1e-9, "zero Rayleigh damping changes nothing")

-- altitude: ISA density
local isa = ttail.isa(0)
t:near(isa.rho, 1.225, 1e-4, "ttail.isa(0).rho")
t:near(ttail.isa(20000).rho, 0.0880349, 1e-4, "ttail.isa(20 km).rho")
t:raises(function() ttail.isa(1e6) end, "ttail.isa: altitude 1e%+06 m outside %-5000", "isa: altitude out of range")
-- a density sweep over altitude: each entry is the analysis at ISA density
local sweep = ttail.density_sweep{ altitude = { 0, 5000 }, run = function(rho)
  return ttail.flutter{ M = M, K = K, Q = Q, rho = rho, V = { from = 0.5, to = 6, step = 0.1 } }
end }
local direct = ttail.flutter{ M = M, K = K, Q = Q, rho = ttail.isa(5000).rho, V = { from = 0.5, to = 6, step = 0.1 } }
t:ok(#sweep == 2 and sweep[2].altitude == 5000 and sweep[2].rho == ttail.isa(5000).rho, "density_sweep entries")
t:near(sweep[2].speed, direct.speed, 1e-12, "density_sweep: same as the analysis at that density")
t:ok(sweep[2].speed > sweep[1].speed, "thinner air: higher flutter speed (true airspeed)")
t:raises(function() ttail.density_sweep{ rho = {}, run = print } end, "non%-empty list", "density_sweep: empty list")

-- the session solver is the default
ttail.options.solver = "k"
t:ok(ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = V }.solver == "k", "solver defaults to ttail.options.solver")
ttail.options.solver = "pk"

-- stable throughout: no point, r.speed is nil
local r0 = ttail.flutter{ M = M, K = K, Q = Q, rho = 1, V = { 0.5, 1, 1.5 } }
t:ok(r0.speed == nil and #r0.points == 0, "stable range: r.speed is nil")
t:ok(tostring(r0):find("stable", 1, true), "print: stable throughout")

-- bad input is named
local base = { M = M, K = K, Q = Q, rho = 1, V = V }
local function with(changes)
  local o = {}
  for k, v in pairs(base) do o[k] = v end
  for k, v in pairs(changes) do o[k] = v end
  return o
end
t:raises(function() ttail.flutter(with{ V = {} }) end, "'V': empty speed list", "empty speed list")
t:raises(function() ttail.flutter(with{ rho = -1 }) end, "'rho' must be in", "rho <= 0")
t:raises(function() ttail.flutter(with{ rho = 0 }) end, "'rho' must be in", "rho = 0")
t:raises(function() ttail.flutter(with{ Q = function() return ttail.cmatrix(3, 3) end }) end,
  "Q%(.-%) is 3x3, expected 2x2", "Q of the wrong size")
t:raises(function() ttail.flutter(with{ Q = function() return ttail.cmatrix(3, 3) end, exact = true }) end,
  "Q%(.-%) is 3x3, expected 2x2", "Q of the wrong size, exact")
t:raises(function() ttail.flutter(with{ Q = function() error("no data") end }) end, "option 'Q': Q%(0%) raised: .*no data",
  "an error in Q is named")
t:raises(function() ttail.flutter(with{ solver = "x" }) end, "option 'solver'", "unknown solver")
t:raises(function() ttail.flutter(with{ bogus = 1 }) end, "unknown option 'bogus'", "unknown option")
t:raises(function() ttail.flutter(with{ K = ttail.matrix(3, 3) }) end, "'K' is 3x3", "K of the wrong size")
t:raises(function() ttail.flutter{ K = K, Q = Q, rho = 1, V = V } end, "'M' is required", "M missing")
t:raises(function() ttail.flutter(with{ V = { 1, -2 } }) end, "'V'", "negative speed")
t:raises(function() ttail.flutter(with{ damping = { zeta = { 0.1 }, g = { 0.1 } } }) end, "one of", "two damping kinds")
t:raises(function() r:write(tmp, "xls") end, "format", "r:write: unknown format")
t:raises(function() r:plot{ kind = "xy" } end, "kind", "r:plot: unknown kind")

-- plots through ttail.plot, in the terminal
if type(ttail.plot) == "function" and (os.getenv("GNUPLOT") or "") ~= "" then
  local txt = r:plot{ kind = "vg", term = "dumb", print = false, yrange = { -0.5, 0.5 } }
  t:ok(type(txt) == "string" and txt:find("V [m/s]", 1, true) and txt:find("mode 1", 1, true),
    "r:plot vg in the terminal", txt)
  local png = os.tmpname() .. ".png"
  t:ok(r:plot{ kind = "vg", output = png } == png, "r:plot to a PNG file")
  local f = io.open(png, "rb")
  t:ok(f and f:read(4) == "\137PNG", "the PNG file has its signature")
  if f then f:close() end
  os.remove(png)
  txt = r:plot{ kind = "vf", term = "dumb", print = false }
  t:ok(type(txt) == "string" and #txt > 100, "r:plot vf in the terminal")
  txt = r:plot{ kind = "root", term = "dumb", print = false }
  t:ok(type(txt) == "string" and #txt > 100, "r:plot root locus in the terminal")
else
  t:skip("r:plot", "ttail.plot or gnuplot not available")
end

t:done()
