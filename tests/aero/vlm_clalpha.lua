-- Steady VLM lift slopes against validation/reference/vlm_rectangular_wing_CLalpha_computed.csv
-- (0.5 % at the same mesh), loads and the spanwise distribution of m:steady.
local t = require("ttail.tap").new()
local vdir = (os.getenv("top_srcdir") or ".") .. "/../shared/validation/reference"

local function wing(AR, nchord, nspan)
  local m = ttail.model{ bref = 0.5 }
  m:surface{ "wing", le = { { 0, -AR / 2, 0 }, { 0, AR / 2, 0 } }, chord = { 1, 1 },
    nspan = nspan, nchord = nchord, pivot = { 0.25, 0, 0 } }
  return m
end

local f = io.open(vdir .. "/vlm_rectangular_wing_CLalpha_computed.csv")
if not f then
  t:skip("CLalpha table", "no validation data in " .. vdir)
else
  f:read("l")
  for line in f:lines() do
    local AR, nc, ns, cla = line:match("^([%d.]+),(%d+),(%d+),([%d.]+)")
    AR, nc, ns, cla = tonumber(AR), tonumber(nc), tonumber(ns), tonumber(cla)
    if AR == 11.04 then
      -- the PanelAero simplewing: chord 0.1 m, span 1.104 m
      local m = ttail.model{ bref = 0.05 }
      m:surface{ "wing", le = { { 0, -0.552, 0 }, { 0, 0.552, 0 } }, chord = { 0.1, 0.1 },
        nspan = ns, nchord = nc }
      local a = 0.01
      t:near(m:steady{ aoa = a }.CL.wing / math.rad(a), cla, 0.005,
        ("simplewing AR 11.04 CLalpha %.4f"):format(cla))
    else
      local a = 0.01
      local st = wing(AR, nc, ns):steady{ aoa = a, V = 10, rho = 1.2 }
      t:near(st.CL.wing / math.rad(a), cla, 0.005,
        ("AR %g, %d x %d boxes: CLalpha %.4f"):format(AR, nc, ns, cla))
    end
  end
  f:close()
end

-- loads: lift = CL q S, sum of box forces, strips add up, symmetric distribution
local m = wing(4, 4, 16)
local st = m:steady{ V = 50, rho = 1.225, incidence = { wing = 2 } }
local q = 0.5 * 1.225 * 50 ^ 2
t:near(st.q, q, 1e-14, "dynamic pressure")
t:near(st.lift.wing, st.CL.wing * q * 4, 1e-12, "lift = CL q S")
local sum, lz = 0, 0
for _, l in ipairs(st:loads()) do sum = sum + l.force[3]; lz = lz + 1 end
t:ok(lz == 64, "one load per box")
t:near(sum, st.force.wing[3], 1e-12, "box forces add up to the surface force")
local sl = 0
for _, s in ipairs(st.strips.wing) do sl = sl + s.lift end
t:near(sl, st.lift.wing, 1e-12, "strip lifts add up to the surface lift")
local s1, s16 = st.strips.wing[1], st.strips.wing[16]
t:near(s1.lift, s16.lift, 1e-10, "lift distribution is symmetric")
t:ok(st.strips.wing[8].cl > s1.cl, "section lift falls towards the tips")
t:near(st.CL.wing, m:steady{ aoa = 2 }.CL.wing, 1e-12, "incidence about the pivot equals the same angle of attack")
t:ok(st.CL.wing > 0, "nose-up incidence gives positive lift")
local st0 = m:steady{}
t:near(st0.CL.wing, 0, 1e-14, "no incidence, no lift", true)
local stm = m:steady{ aoa = 2, mach = 0.5 }
t:ok(stm.CL.wing > st.CL.wing * 1.05, "compressibility raises the lift slope")
t:ok(tostring(st):find("wing%s+0%.%d+"), "print(st) lists CL per surface")
t:raises(function() m:steady{ mach = 1 } end, "subsonic only", "Mach >= 1 is refused")
t:raises(function() m:steady{ V = -1 } end, "m:steady: option 'V' must be in %[0.001, 100000%] m/s %(got %-1%)", "negative speed")
t:raises(function() m:steady{ v = 1 } end, "unknown option 'v'", "unknown option")
t:done()
