-- m:gaf: splines to a node and to a beam, Q(k -> 0) against the steady VLM
-- derivatives, caching, GAF tables, bad input.
local t = require("ttail.tap").new()

-- A rigid wing on a node with heave and pitch springs: two rigid modes.
-- z lifts the whole model (the cache tests keep it off the floor plane).
local function hub_wing(z)
  z = z or 0
  local m = ttail.model{ bref = 0.5 }
  m:node{ "hub", at = { 0.25, 0, z } }
  m:mass{ at = "hub", mass = 10, inertia = { 1, 2, 3, 0, 0, 0 } }
  m:spring{ at = "hub", k = { 0, 0, 1000, 0, 500, 0 } }
  m:clamp("hub", "1246")
  m:surface{ "wing", le = { { 0, -2, z }, { 0, 2, z } }, chord = { 1, 1 }, nspan = 16, nchord = 4,
    structure = "hub", pivot = { 0.25, 0, z } }
  return m
end
local m = hub_wing()
local md = m:modes{ n = 2 }
local u1 = md:shape(1, "hub")
local _, th2 = md:shape(2, "hub")
local ah, ap = u1[3], th2[2]
t:ok(math.abs(math.abs(ah) - 1 / math.sqrt(10)) < 1e-8 and math.abs(math.abs(ap) - 1 / math.sqrt(2)) < 1e-8,
  "modes: heave then pitch, mass-normalised")
local Q0 = m:gaf{ k = 0, nmodes = 2 }
local d = 1e-3
local st = m:steady{ incidence = { wing = d } }
local dr = math.rad(d)
local dL = st.lift.wing / (st.q * dr)
local My = st.moment.wing[2] + 0.25 * st.force.wing[3]     -- about the pivot (0.25, 0, 0)
local dM = My / (st.q * dr)
t:near(Q0:get(1, 2), ah * ap * dL, 1e-6, "Q(0) heave/pitch = steady dL/dtheta / q (mode scaling)")
t:near(Q0:get(2, 2), ap * ap * dM, 1e-6, "Q(0) pitch/pitch = steady dM/dtheta / q about the pivot")
t:near(Q0:get(1, 1), 0, 1e-12, "Q(0): no steady force from heave", true)
local Qs = m:gaf{ k = 1e-5, nmodes = 2 }
local re, im = Qs:get(1, 2)
t:near(re, ah * ap * dL, 1e-4, "Q(k -> 0) tends to the steady derivative")
local hr, hi = m:gaf{ k = 0.2, nmodes = 2 }:get(1, 1)
t:ok(hi * ah * ah < 0, "heave damping: Im Q11 < 0 (force opposes velocity)")

-- a list of k, the cache, and model edits. The cache model's wing sits
-- above the floor plane and its tail is off the hub, so that the floor
-- toggle and the edit below each move Q(1,2) by a large, known amount: a
-- stale cache cannot pass on rounding.
local function add_canard(c)
  c:surface{ "canard", le = { { -3, -1, 1.2 }, { -3, 1, 1.2 } }, chord = { 0.5, 0.5 }, nspan = 8,
    nchord = 2, structure = "hub" }
end
local function cache_model(with_canard)
  local c = hub_wing(1)
  c:surface{ "tail", le = { { 4, -1, 1.5 }, { 4, 1, 1.5 } }, chord = { 1, 1 }, nspan = 40, nchord = 8,
    structure = "hub" }
  if with_canard then add_canard(c) end
  return c
end
local function rel(x, y) return math.abs(x - y) / math.abs(y) end
local big = cache_model(false)
local t0 = os.clock()
local L1 = big:gaf{ k = { 0.1, 0.3 }, nmodes = 2, mach = 0.3 }
local t1 = os.clock()
local L2 = big:gaf{ k = { 0.3, 0.1 }, nmodes = 2, mach = 0.3 }
local t2 = os.clock()
local a, b = L1[1]:get(1, 2)
local c, e = L2[2]:get(1, 2)
t:ok(#L1 == 2 and a == c and b == e, "a list of k gives a list of matrices; cached values are identical")
t:ok(t2 - t1 < 0.5 * (t1 - t0), ("cached call is faster (%.4f s vs %.4f s)"):format(t2 - t1, t1 - t0))
local Qf = big:gaf{ k = 0.1, nmodes = 2, mach = 0.3, floor = true }:get(1, 2)
local Qf_fresh = cache_model(false):gaf{ k = 0.1, nmodes = 2, mach = 0.3, floor = true }:get(1, 2)
t:ok(rel(Qf, a) > 0.01 and rel(Qf, Qf_fresh) < 1e-12,
  ("the floor toggle is part of the cache key (Q12 %.6g without, %.6g with)"):format(a, Qf))
add_canard(big)
local edited = big:gaf{ k = 0.1, nmodes = 2, mach = 0.3 }:get(1, 2)
local fresh = cache_model(true):gaf{ k = 0.1, nmodes = 2, mach = 0.3 }:get(1, 2)
t:ok(rel(edited, a) > 0.01 and rel(edited, fresh) < 1e-12,
  ("a model edit invalidates the cache (Q12 %.6g before, %.6g after, %.6g fresh)"):format(a, edited, fresh))

-- GAF tables
local T = m:gaf{ k = { 0, 0.1, 0.2, 0.4, 0.8 }, nmodes = 2, interp = "spline" }
t:ok(tostring(T):find("2 modes, 5 values"), "gaftable prints its size")
local x = T(0.2)
local y = m:gaf{ k = 0.2, nmodes = 2 }
t:near((x:get(1, 2)), (y:get(1, 2)), 1e-12, "table at a node equals the direct value")
local z = T:eval(0.3)
local w = m:gaf{ k = 0.3, nmodes = 2 }
t:near((z:get(1, 2)), (w:get(1, 2)), 5e-3, "spline table between nodes")
local Tl = m:gaf{ k = { 0.1, 0.2 }, nmodes = 2, interp = "linear" }
local l1, l2 = m:gaf{ k = 0.1, nmodes = 2 }, m:gaf{ k = 0.2, nmodes = 2 }
t:near((Tl(0.15):get(2, 2)), 0.5 * (l1:get(2, 2) + l2:get(2, 2)), 1e-12, "linear table")

-- a surface on a beam: every box follows the beam
local bm = ttail.model{ bref = 0.5 }
bm:beam{ "spar", from = { 0.35, 0, 0 }, to = { 0.35, 4, 0 }, elements = 8, EA = math.huge, GJ = 1e5,
  EI_flap = 2e5, EI_chord = math.huge, chord_axis = { 1, 0, 0 }, mass = 5, inertia = 0.5, cg = 0.1 }
bm:clamp("spar.root")
bm:surface{ "w", le = { { 0, 0, 0 }, { 0, 4, 0 } }, chord = { 1, 1 }, nspan = 8, nchord = 4, structure = "spar" }
local Qb = bm:gaf{ k = 0.1, nmodes = 3 }
t:ok(Qb.rows == 3 and Qb.cols == 3, "beam-splined wing: 3 x 3 GAF")

-- bad input
local bad = ttail.model{}
bad:surface{ "htp", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 2, structure = "x" }
bad:beam{ "y", from = { 0, 0, 0 }, to = { 0, 1, 0 }, elements = 2, EA = 1e6, GJ = 1e6, EI_flap = 1e6,
  EI_chord = 1e6, chord_axis = { 1, 0, 0 }, mass = 1, inertia = 1, cg = 0 }
bad:clamp("y.root")
t:raises(function() bad:gaf{ k = 0.1, nmodes = 2 } end, "m:gaf: surface 'htp': unknown structure 'x'", "surface splined to an unknown beam")
t:raises(function() m:gaf{ k = -0.1, nmodes = 2 } end, "m:gaf: option 'k' must be in %[0, 100%] %(got %-0.1%)", "k < 0")
t:raises(function() m:gaf{ k = 0.1, nmodes = 2, mach = 1.2 } end, "subsonic only", "Mach >= 1")
t:raises(function() m:gaf{ k = 0.1 } end, "'nmodes' is required", "nmodes missing")
t:raises(function() m:gaf{ k = 0.1, nmodes = 2, method = "xyz" } end, "method 'xyz'", "unknown method")
t:raises(function() m:gaf{ k = { 0.2, 0.2 }, nmodes = 2, interp = "linear" } end,
  "m:gaf: reduced frequency 0.2 appears twice in the table", "table k must be distinct")
local Tu = m:gaf{ k = { 0.2, 0.1 }, nmodes = 2, interp = "linear" }
local ku = Tu:kvalues()
t:ok(ku[1] == 0.1 and ku[2] == 0.2 and rel((Tu(0.15):get(2, 2)), (Tl(0.15):get(2, 2))) < 1e-15,
  "the table sorts its k")
-- beyond the ends a spline table continues along the end cubic's tangent
local Ts = m:gaf{ k = { 0.1, 0.2, 0.4 }, nmodes = 2, interp = "spline" }
local q1, q2 = Ts(0.4), Ts(0.45)
local h = 1e-6
local slope = ((Ts(0.4):get(1, 2)) - (Ts(0.4 - h):get(1, 2))) / h
t:near((q2:get(1, 2)), (q1:get(1, 2)) + 0.05 * slope, 1e-6, "spline table: tangent extrapolation")
t:done()
