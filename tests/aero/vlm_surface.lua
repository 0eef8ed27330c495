-- m:surface argument checks, storage and m:boxes geometry (ttail-methods(7) 3.1).
local t = require("ttail.tap").new()

local m = ttail.model{ name = "wing", bref = 0.5 }
m:surface{ "wing", le = { { 0, -1, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 8, nchord = 4 }
local b = m:boxes()
t:ok(#b == 32, "8 x 4 boxes")
t:near(b[1].corners[1][2], -1, 1e-15, "box 1 corner 1 at the left leading edge", true)
t:near(b[1].corners[2][1], 0.25, 1e-15, "corner 2 is the trailing edge left", true)
t:near(b[1].corners[4][2], -0.75, 1e-15, "corner 4 is the leading edge right", true)
t:near(b[2].corners[1][1], 0.25, 1e-15, "box 2 is the next chordwise box", true)
t:near(b[5].corners[1][2], -0.75, 1e-15, "box 5 starts the second strip", true)
t:near(b[1].normal[3], 1, 1e-15, "normal up for a left-to-right wing")
t:near(b[1].control[1], 0.1875, 1e-15, "control point at 3/4 chord")
t:near(b[1].load[1], 0.0625, 1e-15, "load point at 1/4 chord")
t:near(b[1].control[2], -0.875, 1e-15, "control point at mid-span")
t:near(b[1].area, 0.0625, 1e-14, "box area")
t:near(b[1].chord, 0.25, 1e-14, "box chord")
t:ok(b[1].surface == "wing" and b[1].strip == 1 and b[1].row == 1, "box names its surface")
t:ok(tostring(m):find("1 surface, 32 boxes"), "print(model) counts the boxes")

-- a fin defined root to tip has its normal along -y
local f = ttail.model{}
f:surface{ "fin", le = { { 0, 0, 0 }, { 0.3, 0, 0.5 } }, chord = { 0.4, 0.4 }, nspan = 2, nchord = 2 }
t:near(f:boxes()[1].normal[2], -1, 1e-15, "fin normal is -y")

-- cosine spacing and explicit fractions
local c = ttail.model{}
c:surface{ "w", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 4,
  chord_spacing = "cosine" }
local bc = c:boxes()
t:near(bc[1].chord, 0.5 * (1 - math.cos(math.pi / 4)), 1e-14, "cosine chordwise spacing")
c:surface{ "v", le = { { 0, 2, 0 }, { 0, 3, 0 } }, chord = { 1, 1 }, nchord = 1,
  span_frac = { 0, 0.2, 1 } }
local bv = c:boxes()
t:ok(#bv == 10, "explicit span fractions give nspan")
t:near(bv[9].area, 0.2, 1e-14, "explicit fraction sets the strip width")

-- incidence about the pivot and angle of attack
local p = ttail.model{}
p:surface{ "htp", le = { { 0, -1, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 2, nchord = 1,
  pivot = { 0.25, 0, 0 } }
local bi = p:boxes{ incidence = { htp = 10 } }
t:near(bi[1].normal[1], math.sin(math.rad(10)), 1e-14, "incidence tilts the normal forward (nose up)")
t:near(bi[1].corners[1][3], 0.25 * math.sin(math.rad(10)), 1e-14, "leading edge rises about the pivot")
local ba = p:boxes{ aoa = 5 }
t:near(ba[1].normal[1], math.sin(math.rad(5)), 1e-14, "angle of attack rotates the model")

-- bad input names the argument
local bad = ttail.model{}
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 0, nchord = 1 } end,
  "m:surface: surface 's': nspan must be in 1%.%.1000 %(got 0%)", "nspan < 1")
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 0 } end,
  "m:surface: surface 's': nchord must be in 1%.%.1000 %(got 0%)", "nchord < 1")
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 0, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 1 } end,
  "m:surface: surface 's': box 1 .* zero area", "zero-span box")
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 0, 0 }, nspan = 1, nchord = 1 } end,
  "zero area", "zero-chord box")
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 1, foo = 1 } end,
  "unknown option 'foo'", "unknown option")
t:raises(function() bad:surface{ le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 1 } end,
  "name", "missing name")
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 1 } end,
  "'le'", "bad le")
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nchord = 1, span_frac = { 0, 0.7, 0.5, 1 } } end,
  "span_frac must increase", "fractions not increasing")
bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 1 }
t:raises(function() bad:surface{ "s", le = { { 0, 0, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 1, nchord = 1 } end,
  "exists", "duplicate name")
t:raises(function() bad:boxes{ incidence = { s = 2 } } end, "no pivot", "incidence needs a pivot")
t:raises(function() bad:boxes{ incidence = { q = 2 } } end, "unknown surface 'q'", "incidence of an unknown surface")
-- misaligned strips of surfaces in nearly the same plane: a warning on stderr, not an error
local ttail_bin = os.getenv("TTAIL")
if not ttail_bin then
  t:skip("alignment warning", "TTAIL not set")
else
  local function run(tail_nspan, tail_z)
    local name = os.tmpname()
    local f = io.open(name, "w")
    f:write(([[
local m = ttail.model{}
m:surface{ "wing", le = { { 0, -1, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = 8, nchord = 2 }
m:surface{ "tail", le = { { 3, -1, %g }, { 3, 1, %g } }, chord = { 1, 1 }, nspan = %d, nchord = 2 }
print("defined", #m:boxes())
]]):format(tail_z, tail_z, tail_nspan))
    f:close()
    local p = io.popen(("%q %q 2>&1"):format(ttail_bin, name))
    local out = p:read("a")
    p:close()
    os.remove(name)
    return out
  end
  local out = run(5, 0)
  t:ok(out:find("warning: surfaces 'tail' and 'wing'") and out:find("defined\t26"),
    "misaligned strips in the same plane: warning, surface still defined", out)
  t:ok(not run(8, 0):find("warning"), "aligned strips: no warning")
  t:ok(not run(5, 0.5):find("warning"), "surfaces in different planes: no warning")
end
t:done()
