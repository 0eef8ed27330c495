-- m:simulate, the amplitude check of ttail-methods(7) 9.5: as the motion's
-- amplitude grows (1e-4, 1e-3, 1e-2 of bref, the largest vertex
-- displacement), the time-marched first harmonic departs from the march's
-- own small-amplitude limit (the run at 1e-5 bref) as the square of the
-- amplitude, 100 per decade; the gap to the linear GAF is the two models'
-- zero-amplitude difference, the same at every amplitude. Coarse
-- canonical T-tail at 3 deg, 150 m/s, fin torsion (mode 1), k = 0.1; each
-- harmonic of the forces less those of the zero-amplitude march (the
-- start-up transient that the steady state's rounding leaves).
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nspan = 6, nchord = 4, htp_nspan = 12 })
local base = { V = 150, rho = 1.225, incidence = 3, nmodes = 2, progress = false, cycles = 2 }
local function run(a)
  local c = { motion = { mode = 1, k = 0.1, amplitude = a } }
  for k, v in pairs(base) do c[k] = v end
  return assert(m:simulate(c))
end
-- norm of (H - G) over the norm of G, column 1 of each
local function rel(H, G, jg)
  local num, den = 0, 0
  for i = 1, G.rows do
    local hr, hi = H:get(i, 1)
    local gr, gi = G:get(i, jg or 1)
    num, den = num + (hr - gr) ^ 2 + (hi - gi) ^ 2, den + gr ^ 2 + gi ^ 2
  end
  return math.sqrt(num / den)
end

local s0 = run(0)
local umax = s0.umax[1]
local amps = { 1e-5, 1e-4, 1e-3, 1e-2 }
local H = {}
for i, a in ipairs(amps) do H[i] = run(a * m.bref / umax):harmonic { base = s0 } end
local D = {}
for i = 2, 4 do D[i] = rel(H[i], H[1]) end
print(("# departure from the 1e-5 run: %.4g at 1e-4, %.4g at 1e-3, %.4g at 1e-2 bref; /a^2: %.4g %.4g %.4g")
  :format(D[2], D[3], D[4], D[2] / amps[2] ^ 2, D[3] / amps[3] ^ 2, D[4] / amps[4] ^ 2))
-- measured 3.4e-7 at 1e-2 (D / a**2 = 0.00341)
t:near(D[4] / amps[4] ^ 2, 0.00341, 0.1, "departure / a**2 at 1e-2 bref")
-- 100 per decade: (a2**2 - a0**2) / (a1**2 - a0**2) with a0 = 1e-5 the
-- reference; measured 99.85 from 1e-3 to 1e-2, and 82.6 from 1e-4 to 1e-3,
-- where the reference's rounding (5e-16 of the steady loads over a, about
-- 1e-11 of the column at 1e-5) is a fifth of the departure at 1e-4
t:near(D[4] / D[3], 100.01, 0.03, "departure x 100 from 1e-3 to 1e-2 bref (square law)")
t:near(D[3] / D[2], 101.0, 0.3, "departure x 100 from 1e-4 to 1e-3 bref (square law, the reference's rounding)")

-- the gap to the linear GAF: the models' difference at zero amplitude,
-- not a nonlinearity (measured 3e-5 of the column at every amplitude)
local Q = m:gaf { method = "uvlm", convection = "discrete", incidence = 3, k = 0.1, nmodes = 2 }
local g2, g3 = rel(H[2], Q, 1), rel(H[3], Q, 1)
t:ok(g2 < 1e-3, "the march within 0.1 % of the linear GAF at 1e-4 bref", g2)
t:near(g3, g2, 0.01, "the gap to the linear GAF the same at 1e-4 and 1e-3 bref (the zero-amplitude difference)")

-- s:harmonic's base
t:raises(function() H[2] = run(1e-4):harmonic { base = m } end, "option 'base' must be a result of m:simulate",
  "harmonic: base must be a simulation")
local short = assert(m:simulate { V = 150, nmodes = 2, progress = false, steps = 5,
  motion = { mode = 1, k = 0.1, amplitude = 0 } })
t:raises(function() run(1e-4):harmonic { base = short } end, "option 'base' must be a march of the same steps",
  "harmonic: base of other steps")
t:done()
