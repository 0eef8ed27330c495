-- The structure's Lua interface: node names and merging, links, shapes at
-- points, the printed table, CSV output and plots.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { htp = "beam" })
local nodes = m:nodes()
t:ok(#nodes == 13 + 8, "fin (13 nodes) and HTP (9 nodes) share the fin tip: 21 nodes")
t:ok(m:node("htp.4").index == m:node("fin.tip").index, "HTP mid node merged with the fin tip")
t:ok(m:node("fin.0").index == m:node("fin.root").index and m:node("fin.12").index == m:node("fin.tip").index,
  "root/tip aliases of 0-based node numbers")
local tip = m:node("fin.tip")
t:ok(tip[1] == 0.5 and tip[2] == 0 and tip[3] == 6 and tip.name == "fin.12", "node position and primary name")
local beams = m:beams()
t:ok(#beams == 2 and beams[2].name == "htp" and beams[2].elements == 8 and beams[2].nodes[5] == "fin.12",
  "beam list with node names")

-- A rigid link to a named node carrying the HTP mass at its cg is the
-- lumped model with a cg offset.
local lumped = ttail.case("canonical_ttail"):modes { n = 3 }
local l = ttail.model { name = "linked" }
l:beam { "fin", from = { 0.5, 0, 0 }, to = { 0.5, 0, 6 }, elements = 12, EA = math.huge, GJ = 1e6,
  EI_flap = 1e7, EI_chord = math.huge, chord_axis = { 1, 0, 0 }, mass = 35, inertia = 8, cg = 0.2 }
l:clamp("fin.root")
local cgn = l:node { "htp_cg", at = { 0.7, 0, 6 } }
t:ok(cgn.name == "htp_cg" and l:node("htp_cg")[1] == 0.7, "named node created and found")
local M = 35 * 8
l:mass { at = "htp_cg", mass = M, inertia = { 35 * 8 ^ 3 / 12, 64 - M * 0.04, 35 * 8 ^ 3 / 12 + 64 - M * 0.04 } }
l:link("fin.tip", "htp_cg")
local lm = l:modes { n = 3 }
for i = 1, 3 do
  t:near(lm.frequency[i], lumped.frequency[i], 1e-9, ("linked mass model mode %d matches the lumped model"):format(i))
end

-- A named node that nothing uses stays fixed and costs no DOF.
local spare = ttail.case("canonical_ttail")
local before = spare:modes { n = 2 }
spare:node { "spare", at = { 9, 9, 9 } }
local after = spare:modes { n = 2 }
t:ok(after.ndof == before.ndof, "unused node adds no DOF")
t:near(after.frequency[1], before.frequency[1], 1e-12, "unused node leaves the frequencies")
local us = after:shape(1, "spare")
t:ok(us[1] == 0 and us[2] == 0 and us[3] == 0, "unused node does not move")

-- Shapes: a point off the axis moves with the rigid arm of its section.
local md = ttail.case("goland"):modes { n = 3 }
local u0, th0 = md:shape(2, "wing.10")
local p = { 0.6035 + 0.9, 3.048, 0.05 }
local u, th = md:shape(2, p)               -- nearest beam by default
local d = { p[1] - 0.33 * 1.8288, 0, p[3] }
local want = { u0[1] + th0[2] * d[3] - th0[3] * d[2], u0[2] + th0[3] * d[1] - th0[1] * d[3],
  u0[3] + th0[1] * d[2] - th0[2] * d[1] }
t:near(u[3], want[3], 1e-12, "point at a node: u + theta x d", true)
t:near(th[1], th0[1], 1e-14, "point rotates with its section", true)
local ua = md:shape(1, { 0.6035, 1.0, 0 }, "wing")
local ub = md:shape(1, { 0.6035, 1.0, 0 })
t:ok(ua[3] == ub[3] and ua[3] ~= 0, "naming the beam equals the default nearest beam")

-- Print, CSV and plot
local cm = ttail.case("canonical_ttail"):modes { n = 3 }
local s = tostring(cm)
t:ok(s:find("modes of 'canonical_ttail'") and s:find("Hz") and s:find("rad/s") and s:find("gen. mass"),
  "printed table has its header", s)
t:ok(s:find("\n +1 +1%.635%d* +10%.27%d* +1 +fin torsion"), "printed row: mode, Hz, rad/s, mass, description", s)
t:ok(cm:find("^fin bending") == 2 and cm:find("^2nd fin bending") == 3 and cm:find("htp") == nil,
  "modes:find by description")
local dir = os.getenv("top_builddir") or "."
local path = dir .. "/tests/struct_api_modes.csv"
t:ok(cm:write(path), "summary CSV written")
local f = io.open(path)
local header, rows = f:read("l"), {}
for line in f:lines() do rows[#rows + 1] = line end
f:close()
t:ok(header == "mode,frequency_hz,omega_rad_s,genmass,description" and #rows == 3, "summary CSV layout")
t:near(tonumber(rows[2]:match("^2,([^,]+)")), cm.frequency[2], 1e-15, "CSV keeps full precision")
t:ok(rows[3]:match(",2nd fin bending$"), "CSV description column")
t:ok(cm:write(path, "shapes"), "shapes CSV written")
local n = 0
for _ in io.lines(path) do n = n + 1 end
t:ok(n == 1 + 3 * 13, "one shape row per mode and node")
os.remove(path)
t:raises(function() cm:write(path, "f06") end, "WHAT must be", "unknown CSV kind")

if type(ttail.plot) ~= "function" then
  t:skip("modes:plot draws through ttail.plot", "ttail.plot is not available")
  local ok, msg = cm:plot { mode = 1 }
  t:ok(ok == nil and msg:find("not available"), "modes:plot says why it cannot plot")
elseif (os.getenv("GNUPLOT") or "") == "" then
  t:skip("modes:plot draws through ttail.plot", "gnuplot not found")
else
  local png = dir .. "/tests/struct_api_mode.png"
  local ok, msg = cm:plot { mode = 2, term = "png", output = png }
  local pf = io.open(png, "rb")
  local sig = pf and pf:read(4)
  if pf then pf:close() end
  t:ok(ok and sig == "\137PNG", "modes:plot wrote a PNG of the deformed structure", msg)
  os.remove(png)
  local text = cm:plot { mode = 1, term = "dumb", print = false }
  t:ok(type(text) == "string" and #text > 100, "modes:plot draws in text (dumb terminal)")
end
do
  local cl = ttail.case("hale")
  local x = cl:modes { n = 2 }
  do local closing <close> = x end
  t:ok(tostring(x) == "ttail.modes (closed)", "closed modes print as such")
  t:raises(function() x:shape(1, "wing.tip") end, "modes:shape: the ttail.modes is closed", "closed modes refuse queries")
  local y = cl:modes { n = 2 }
  do local closing <close> = cl end
  t:raises(function() y:shape(1, "wing.tip") end, "calling 'shape' on bad self %(the ttail.model of these modes is closed%)", "modes of a closed model refuse queries")
end
t:raises(function() cm:plot { mode = 9 } end, "out of range", "plot mode checked")
t:raises(function() cm:plot { colour = 1 } end, "unknown option 'colour'", "plot options checked")
t:done()
