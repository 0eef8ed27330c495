-- Reliability of the aerodynamic and UVLM bindings: a model closed by Lua
-- running while a binding reads its options (an __index metamethod), non-
-- finite and out-of-range numbers, bounded counts and memory, surfaces in
-- the plane of an image system, and messages that name the Lua function.
local t = require("ttail.tap").new()

local function wing()
  local m = ttail.model{ name = "w", bref = 0.5 }
  m:beam{ "b", from = { 0, 0, 0 }, to = { 0, 2, 0 }, elements = 4, GJ = 1e4, EI_flap = 2e4,
          EI_chord = 1e6, mass = 2, inertia = 0.05 }
  m:clamp("b.root")
  m:surface{ "w", le = { { -0.25, 0, 0 }, { -0.25, 2, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 2,
             structure = "b", pivot = { 0, 0, 0 } }
  return m
end

-- opts with an __index that closes m the first time key is read, and
-- returns value for it (plain options come from the table itself)
local function closing(m, opts, key, value)
  return setmetatable(opts, { __index = function(_, k)
    if k == key then getmetatable(m).__gc(m); return value end
  end })
end

-- The model closed in the middle of each binding: an error that says so,
-- never a use of the freed model.
local calls = {
  { "m:surface", function(m, o) m:surface(o) end,
    { "s2", le = { { 0, 3, 0 }, { 0, 4, 0 } }, chord = { 1, 1 }, nspan = 2 }, "nchord", 2 },
  { "m:boxes", function(m, o) m:boxes(o) end, {}, "incidence", 1 },
  { "m:steady", function(m, o) m:steady(o) end, { V = 10 }, "incidence", 1 },
  { "m:steady rho", function(m, o) m:steady(o) end, { V = 10 }, "rho", 1.2 },
  { "m:aic", function(m, o) m:aic(o) end, { k = 0.1 }, "incidence", 1 },
  { "m:gaf dlm", function(m, o) m:gaf(o) end, { k = 0.1, nmodes = 2 }, "interp", "linear" },
  { "m:gaf aim", function(m, o) m:gaf(o) end, { method = "aim", nmodes = 2 }, "k", 0.1 },
  { "m:gaf csir", function(m, o) m:gaf(o) end, { method = "csir", k = 0.1 }, "nmodes", 2 },
  { "m:gaf uvlm", function(m, o) m:gaf(o) end, { method = "uvlm", k = 0.1, wake = 2 }, "nmodes", 2 },
  { "m:flutter uvlm", function(m, o) m:flutter(o) end,
    { method = "uvlm", nmodes = 2, rho = 1.2, progress = false, wake = 2 }, "V", { 10, 20 } },
  { "m:statespace", function(m, o) m:statespace(o) end, { V = 20, wake = 2 }, "nmodes", 2 },
  { "m:statespace incidence", function(m, o) m:statespace(o) end, { V = 20, wake = 2, nmodes = 2 },
    "incidence", 1 },
}
for _, c in ipairs(calls) do
  local m = wing()
  local o = closing(m, c[3], c[4], c[5])
  t:raises(function() c[2](m, o) end, "model is closed", c[1] .. ": model closed while its options are read")
end
do  -- the method name from __index, anchored while it is used
  local m = wing()
  local o = setmetatable({ k = 0.1, nmodes = 2 }, { __index = function(_, k)
    if k == "method" then collectgarbage(); return "d" .. ("lm"):rep(1) end end })
  t:ok(pcall(m.gaf, m, o), "m:gaf: a method name from __index")
end

-- Non-finite and out-of-range numbers.
local m = wing()
local nan, inf = 0 / 0, math.huge
local bad = {
  { function() m:flutter{ method = "uvlm", V = { 10, 20 }, nmodes = 2, incidence = nan, progress = false } end,
    "m:flutter: option 'incidence' must be within %+%-30 deg: the methods are linearised", "uvlm incidence NaN" },
  { function() m:statespace{ V = 20, nmodes = 2, incidence = inf } end,
    "m:statespace: option 'incidence' must be within %+%-30 deg", "statespace incidence inf" },
  { function() m:statespace{ V = 20, nmodes = 2, incidence = { w = nan } } end,
    "m:statespace: option 'incidence' must be within", "statespace incidence table NaN" },
  { function() m:aic{ aoa = 45 } end, "m:aic: option 'aoa' must be within %+%-30 deg:.*got 45%)", "aoa 45" },
  { function() m:boxes{ aoa = nan } end, "m:boxes: option 'aoa' must be within .*got %-?nan%)", "aoa NaN" },
  { function() m:statespace{ V = 20, nmodes = 2, aoa = 31 } end, "m:statespace: option 'aoa' must be within",
    "uvlm aoa 31" },
  { function() m:aic{ k = 1.8e308 } end, "m:aic: option 'k' must be in %[0, 100%] %(got inf%)", "aic k inf" },
  { function() m:aic{ k = 1e300 } end, "m:aic: option 'k' must be in %[0, 100%] %(got 1e%+300%)", "aic k 1e300" },
  { function() m:gaf{ k = { 0.1, inf }, nmodes = 2 } end, "m:gaf: option 'k' must be in %[0, 100%]",
    "gaf k list inf" },
  { function() m:steady{ rho = inf } end, "m:steady: option 'rho' must be in %[1e%-06, 10000%] kg/m3 %(got inf%)",
    "steady rho inf" },
  { function() m:steady{ V = 1e-300 } end, "m:steady: option 'V' must be in %[0.001, 100000%] m/s %(got 1e%-300%)",
    "steady V tiny" },
  { function() m:statespace{ V = 5e-324, nmodes = 2 } end, "m:statespace: option 'V' must be in %[0.001, 100000%]",
    "statespace V denormal" },
  { function() m:flutter{ method = "uvlm", V = { 10, 1e6 }, nmodes = 2, progress = false } end,
    "m:flutter: option 'V': speed 1e%+06 is not in %[0.001, 100000%] m/s", "uvlm V too fast" },
  { function() m:flutter{ method = "uvlm", V = { 10 }, nmodes = 2, rho = inf, progress = false } end,
    "m:flutter: option 'rho' must be in", "uvlm rho inf" },
  { function() m:aic{ mach = 1 } end, "m:aic: option 'mach' must be in %[0, 1%): subsonic only %(got 1%)", "mach 1" },
  { function() m:aic{ mach = nan } end, "m:aic: option 'mach' must be in %[0, 1%)", "mach NaN" },
  { function() m:statespace{ V = 20, nmodes = 2, wake = inf } end,
    "m:statespace: option 'wake': inf chords is longer than 100 chords", "wake inf" },
  { function() m:statespace{ V = 20, nmodes = 2, wake = 1e4 } end,
    "m:statespace: option 'wake': 10000 chords is longer than 100 chords", "wake 1e4" },
  { function() m:surface{ "s2", le = { { 0, 3, 0 }, { 0, 4, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 1000000 } end,
    "m:surface: surface 's2': nchord must be in 1%.%.1000 %(got 1000000%)", "nchord bound" },
  { function() m:surface{ "s2", le = { { 0, 3, nan }, { 0, 4, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 2 } end,
    "m:surface: surface 's2': option 'le' must be {{x,y,z},{x,y,z}} of finite numbers", "le NaN" },
  { function() m:surface{ "s2", le = { { 0, 3, 0 }, { 0, 4, 0 } }, chord = { 1, inf }, nspan = 2, nchord = 2 } end,
    "m:surface: surface 's2': option 'chord' must be {c1, c2} of finite numbers", "chord inf" },
  { function() m:surface{ "s\0x", le = { { 0, 3, 0 }, { 0, 4, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 2 } end,
    "m:surface: the name must not contain NUL bytes", "name with NUL" },
  { function() m:surface{ "s2", le = { { 0, 3, 0 }, { 0, 4, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 2,
                          structure = "b\0c" } end,
    "m:surface: option 'structure' must not contain NUL bytes", "structure with NUL" },
  { function() m:aic{ sym = "half" } end,
    "m:aic: option 'sym' must be \"none\", \"symmetric\" or \"antisymmetric\" %(got \"half\"%)", "sym choice" },
}
for _, b in ipairs(bad) do t:raises(b[1], b[2], b[3]) end
do
  local T = m:gaf{ k = { 0, 0.1, 0.3 }, nmodes = 2, interp = "linear" }
  t:raises(function() return T(inf) end, "gaftable:eval: k must be in %[0, 100%] %(got inf%)", "gaftable T(inf)")
  t:ok(tostring(T):find("from 0 to 0.3", 1, true), "gaftable: %g in its description")
end

-- Memory: estimated before allocating, against ttail.options.memory_limit.
do
  local limit = ttail.options.memory_limit
  ttail.options.memory_limit = 100
  t:raises(function() m:aic{ k = 0.1 } end,
    "m:aic: the aerodynamic influence matrices would need [%d.e%-]+ MB, more than ttail.options.memory_limit",
    "aic memory")
  t:raises(function() m:gaf{ k = 0.1, nmodes = 2 } end, "m:gaf: the aerodynamic influence matrices would need",
    "gaf memory")
  t:raises(function() m:gaf{ method = "csir", k = 0.1, nmodes = 2 } end,
    "m:gaf: the aerodynamic influence matrices would need", "csir memory")
  t:raises(function() m:steady{} end, "m:steady: the vortex lattice matrices would need", "steady memory")
  t:raises(function() m:boxes() end, "m:boxes: the box list would need", "boxes memory")
  t:raises(function() m:statespace{ V = 20, nmodes = 2, wake = 2 } end,
    "m:statespace: the UVLM matrices would need", "statespace memory")
  t:raises(function() m:flutter{ method = "uvlm", V = { 10 }, nmodes = 2, progress = false } end,
    "m:flutter: the UVLM matrices would need", "uvlm flutter memory")
  ttail.options.memory_limit = limit
end

-- Surfaces in the plane of an image system.
do
  local f = ttail.model{}
  f:surface{ "fin", le = { { 0, 0, 0 }, { 0, 0, 2 } }, chord = { 1, 1 }, nspan = 2, nchord = 2 }
  t:raises(function() f:steady{ sym = "symmetric" } end,
    "m:steady: surface 'fin' lies in the symmetry plane y = 0 and coincides with its mirror image",
    "fin in the symmetry plane with sym")
  t:ok(pcall(f.steady, f, { aoa = 2 }), "the same fin without sym")
  local h = ttail.model{}
  h:surface{ "htp", le = { { 0, 0, 0 }, { 0, 2, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 2 }
  t:raises(function() h:aic{ k = 0.1, floor = true } end,
    "m:aic: surface 'htp' lies in the floor plane z = 0 and coincides with its floor image", "surface in the floor")
end

-- Lua-side methods check self; the test hook says what it is.
do
  local st = m:steady{ V = 10, aoa = 2 }
  t:raises(function() st.loads(true) end, "steady:loads: self must be a result of m:steady %(got boolean%)",
    "steady:loads self")
  t:raises(function() getmetatable(st).__tostring(3) end, "steady:__tostring: self must be a result of m:steady",
    "steady:__tostring self")
  local ss = m:statespace{ V = 20, nmodes = 2, wake = 2 }
  t:raises(function() getmetatable(ss).__tostring(5) end,
    "statespace:__tostring: self must be a state space made by m:statespace", "statespace:__tostring self")
  t:raises(function() ss.write({}, "x") end, "statespace:write: self must be a state space", "statespace:write self")
  t:raises(function() m:_steady_gforce{ mode = 1, eps = inf, nmodes = 2 } end,
    "m:_steady_gforce: option 'eps' must be finite", "test hook prefix")
end
t:done()
