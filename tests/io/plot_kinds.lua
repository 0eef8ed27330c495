-- Every plot kind of a result and of the modes, to PNG and SVG (kept in
-- the build directory, tests/plot-output/, to look at) and to text: sizes
-- and signatures, titles that say what was run, the key off the data, the
-- V-f modes near g = 0, a g = 0 line and a flutter marker of their own
-- characters in text, and plots that return nothing once printed.
local t = require("ttail.tap").new()

local probe = ttail.gnuplot()
if not probe then
  t:skip("plot kinds", "gnuplot not installed")
  t:done()
  return
end
probe:close()

local dir = (os.getenv("top_builddir") or ".") .. "/tests/plot-output"
os.execute(("mkdir -p '%s'"):format(dir))

local function png_size(path)
  local f = io.open(path, "rb")
  local data = f and f:read(24) or ""
  if f then f:close() end
  if data:sub(1, 8) ~= "\x89PNG\r\n\x1a\n" or data:sub(13, 16) ~= "IHDR" then return nil end
  return string.unpack(">I4I4", data, 17)
end

-- Remove first, so a file left by an earlier run cannot pass.
local function fresh(name)
  local path = dir .. "/" .. name
  os.remove(path)
  return path
end

local mesh = { nspan = 6, nchord = 4, htp_nspan = 8 }
local m = ttail.case("canonical_ttail", mesh)
-- Four modes: none of them lies along g = 0 all the way (the 60 Hz one does).
local r = m:flutter { method = "aim", rho = 1.225, V = { from = 100, to = 300, step = 10 }, incidence = 3,
  floor = true, nmodes = 4 }
t:ok(r.speed ~= nil, "the aim result flutters in the range")

for _, kind in ipairs { "vg", "vf", "root" } do
  local png = fresh("result-" .. kind .. ".png")
  t:ok(r:plot { kind = kind, output = png, name = m.name } == png, kind .. ": returns the PNG's path")
  local w, h = png_size(png)
  t:ok(w == 640 and h == 480, ("%s: a 640x480 PNG (got %s x %s)"):format(kind, tostring(w), tostring(h)))
  local svg = fresh("result-" .. kind .. ".svg")
  r:plot { kind = kind, output = svg, name = m.name, size = { 800, 600 } }
  local f = io.open(svg)
  local text = f and f:read("a") or ""
  if f then f:close() end
  t:ok(text:find("<svg", 1, true) and text:find("canonical_ttail", 1, true) and text:find("flutter", 1, true),
    kind .. ": SVG with the case in the title and the flutter point in the key")
end

-- The title says what was run.
local title = require("ttail.plot").result_title(r, "vg", m.name)
for _, want in ipairs { "canonical_ttail", "V-g", "aim pk", "floor on", "htp 3 deg", "aoa 0 deg",
  "quadratic on", "chordwise on", "rho 1.225 kg/m3", "Mach 0", "56 boxes", "4 modes", "flutter " } do
  t:ok(title:find(want, 1, true), ("title names %q"):format(want), title)
end
local rd = m:flutter { method = "dlm", rho = 1.225, V = { from = 100, to = 300, step = 10 } }
t:ok(not require("ttail.plot").result_title(rd, "vg"):find("quadratic", 1, true),
  "a dlm title leaves out the switches dlm ignores")

-- Text V-g: the g = 0 row is dots, the flutter point an X, the key below.
local vg = r:plot { kind = "vg", term = "dumb", size = { 79, 30 }, print = false, name = m.name }
t:ok(type(vg) == "string", "vg text returned with print = false")
local zero = vg:match("\n%s*0 |([^\n]*)|")
t:ok(zero and zero:find("%.%.") , "the g = 0 row is drawn with dots", zero)
t:ok(zero and zero:find("X"), "the flutter marker X is on the g = 0 row", zero)
local key1 = vg:match("mode 1 (%S+)")
t:ok(key1 and not key1:find("%."), "mode 1's character is not the g = 0 dot", key1)
t:ok(vg:find("flutter +X"), "the key names the flutter marker")
local axis = vg:find("V [m/s]", 1, true)
t:ok(axis and vg:find("mode 1 ", axis, true), "the key is below the axes, off the data")
local width = 0
for line in vg:gmatch("[^\n]+") do width = math.max(width, #line) end
t:ok(width <= 79, ("the title is wrapped to the text width (widest line %d)"):format(width))

-- V-g: the damping axis clipped at |g| = 0.4 when a mode is damped more
-- (the crossing stays readable), and said so; a yrange given wins.
local gmin = 0
for _, c in ipairs(r.curves) do
  for _, g in ipairs(c.g) do if g == g then gmin = math.min(gmin, g) end end
end
local ticks = {}
for v in vg:gmatch("\n%s*(%-?[%d.]+) [+|]") do ticks[#ticks + 1] = tonumber(v) end
table.sort(ticks)
if gmin < -0.4 then
  t:ok(ticks[1] and ticks[1] >= -0.4 - 1e-9, ("V-g text: damping axis clipped at -0.4 (data to %.3g, lowest tick %s)")
    :format(gmin, tostring(ticks[1])))
else
  t:skip("V-g text: damping axis clipped at -0.4", ("no mode below g = -0.4 (%.3g)"):format(gmin))
end
local vgr = r:plot { kind = "vg", term = "dumb", size = { 79, 30 }, print = false, yrange = { -2, 0.5 } }
t:ok(vgr:find("\n%s*%-2 [+|]"), "V-g text: a yrange given is kept")

-- A series on the right-hand axis: its own tics and label.
local y2 = ttail.plot { series = { { x = { 1, 2, 3 }, y = { 100, 200, 300 }, title = "V" },
  { x = { 1, 2, 3 }, y = { 1.5, 1.6, 1.7 }, title = "f", axis = "y2" } }, y2label = "f [Hz]",
  term = "dumb", print = false }
t:ok(y2:find("[|+] 1%.7\n") and y2:find("[|+] 1%.6\n"), "axis y2: the right-hand axis has the second series' tics", y2)
t:raises(function() ttail.plot { series = { { y = { 1 }, axis = "y3" } } } end,
  "series 1: option 'axis' must be y1 or y2", "axis checked")

-- V-f: the modes near g = 0 by default, every mode on request.
local near, all = {}, {}
local vf = r:plot { kind = "vf", term = "dumb", print = false }
for n in vf:gmatch("mode (%d+) ") do near[#near + 1] = tonumber(n) end
local vfa = r:plot { kind = "vf", term = "dumb", print = false, modes = "all" }
for n in vfa:gmatch("mode (%d+) ") do all[#all + 1] = tonumber(n) end
local want = {}
for i, c in ipairs(r.curves) do
  local top, close = -math.huge, false
  for j, g in ipairs(c.g) do
    if g == g then top = math.max(top, g) end
    if c.f[j] >= r.frequency / 2 and c.f[j] <= 2 * r.frequency then close = true end
  end
  if top >= -0.05 or close then want[#want + 1] = i end
end
table.sort(near)
t:ok(#all == r.nmodes and #near < #all and table.concat(near, ",") == table.concat(want, ","),
  ("V-f: modes %s of %d near g = 0 (all: %d)"):format(table.concat(near, ","), r.nmodes, #all))
local picked = r:plot { kind = "vf", term = "dumb", print = false, modes = { 2 } }
t:ok(picked:find("mode 2", 1, true) and not picked:find("mode 1 ", 1, true), "V-f: modes = {2}")
t:raises(function() r:plot { modes = "some" } end, "r:plot: option 'modes' must be", "modes checked")
t:raises(function() r:plot { margin = -1 } end, "r:plot: option 'margin' must be a non%-negative number",
  "margin checked")
t:raises(function() r:plot { fratio = 0.5 } end, "r:plot: option 'fratio' must be a number of at least 1",
  "fratio checked")
t:raises(function() r:plot { colour = "red" } end, "r:plot: unknown option 'colour'", "strict options")

-- Printed once, nothing returned for the REPL to echo.
local saved, printed = io.write, {}
io.write = function(...) for _, s in ipairs { ... } do printed[#printed + 1] = s end end
local ok, res = pcall(r.plot, r, { kind = "root", term = "dumb" })
io.write = saved
t:ok(ok and res == nil and table.concat(printed):find("root locus", 1, true),
  "a printed plot returns nothing", tostring(res))

-- The modes in 3-D: beams and surfaces, both HTP models.
for _, variant in ipairs { "lumped", "beam" } do
  local mm = ttail.case("canonical_ttail", { htp = variant, nspan = 6, nchord = 4, htp_nspan = 8 })
  local md = mm:modes { n = 3 }
  for i = 1, 3 do
    local png = fresh(("modes-%s-%d.png"):format(variant, i))
    md:plot { mode = i, output = png }
    local w, h = png_size(png)
    t:ok(w == 640 and h == 480, ("modes:plot %s mode %d: PNG"):format(variant, i))
  end
  local svg = fresh(("modes-%s-1.svg"):format(variant))
  md:plot { mode = 1, output = svg }
  local f = io.open(svg)
  local text = f and f:read("a") or ""
  if f then f:close() end
  t:ok(text:find("surfaces, mode 1", 1, true) and text:find("beams, mode 1", 1, true)
    and text:find("undeformed", 1, true), variant .. ": SVG key lists surfaces, beams, undeformed")
  local txt = md:plot { mode = 1, term = "dumb", print = false }
  local out = fresh(("modes-%s-1.txt"):format(variant))
  local g = io.open(out, "w")
  g:write(txt, "\n")
  g:close()
  t:ok(txt:find("surfaces, mode 1", 1, true) and txt:find("fin torsion", 1, true),
    variant .. ": the text plot has the surfaces and names the mode")
end
local bare = ttail.model { name = "bare" }
bare:beam { "b", from = { 0, 0, 0 }, to = { 0, 1, 0 }, elements = 4, EA = 1e9, GJ = 1e5, EI_flap = 1e5,
  EI_chord = 1e6, mass = 1, inertia = 0.1 }
bare:clamp("b.root")
local txt = bare:modes { n = 2 }:plot { term = "dumb", print = false }
t:ok(txt:find("beams, mode 1", 1, true) and txt:find("undeformed", 1, true), "a model without surfaces: beams only")
t:raises(function() bare:modes { n = 2 }:plot { surfaces = 1 } end, "option 'surfaces' must be true or false",
  "surfaces checked")

-- The report's panelling figure: one closed outline per box, one key
-- entry per surface; the report's categorical axis names its tics.
local report = require("ttail.report")
local P = require("ttail.plot")
local plot0, seen = P.plot, nil
P.plot = function(o) seen = o return plot0(o) end
fresh("panelling.png")
local path = report.panelling(m, { output = dir .. "/panelling.png", size = { 640, 480 }, title = "panelling" })
P.plot = plot0
local w, h = png_size(dir .. "/panelling.png")
t:ok(path and w == 640 and h == 480, "report.panelling writes the PNG")
local titled, closed = 0, true
for _, sr in ipairs(seen and seen.series or {}) do
  if sr.title then titled = titled + 1 end
  closed = closed and #sr.x == 5 and sr.x[1] == sr.x[5] and sr.z[1] == sr.z[5]
end
t:ok(seen and #seen.series == #m:boxes() and closed and titled == 2,
  ("report.panelling draws every box (%d outlines of %d boxes, %d surfaces in the key)"):format(
    seen and #seen.series or 0, #m:boxes(), titled))
local cat = report.figure { term = "dumb", print = false, size = { 640, 300 }, panels = { { xrange = { 0.5, 2.5 },
  xticlabels = { "DLM", "AiM" }, series = { { x = { 1, 2 }, y = { 3, 4 }, with = "points" } } } } }
t:ok(cat and cat:find("DLM", 1, true) and cat:find("AiM", 1, true) and not cat:find("1%.5"),
  "report.figure: a categorical axis names its tics, no tics between them", cat)
t:done()
