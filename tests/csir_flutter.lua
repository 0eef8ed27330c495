-- m:flutter with method "aim" and "csir" on the canonical T-tail
-- (VALIDATION.md 1a): at zero incidence exactly the DLM flutter point
-- (targets CSIR 180 m/s floor on, 199 off; AiM 182 / 201; 5 %); with HTP
-- incidence from -9 to +9 deg the flutter speed is not monotonic; the
-- result names the method, the toggles and the terms.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { nspan = 12, htp_nspan = 16, nchord = 8 })
local V = { from = 100, to = 300, step = 5 }
local target = { csir = { on = 180, off = 199 }, aim = { on = 182, off = 201 } }
for _, floor in ipairs{ true, false } do
  local d = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = floor, progress = false }
  local key = floor and "on" or "off"
  for _, meth in ipairs{ "aim", "csir" } do
    local r = m:flutter{ method = meth, rho = 1.225, V = V, floor = floor, progress = false }
    t:near(r.speed, d.speed, 1e-9, ("%s, zero incidence, floor %s: the DLM flutter speed"):format(meth, key))
    t:near(r.speed, target[meth][key], 0.05, ("%s, floor %s: %g m/s within 5 %%"):format(meth, key,
      target[meth][key]))
    print(("# %s floor %s: %.2f m/s %.4f Hz (dlm %.2f)"):format(meth, key, r.speed, r.frequency, d.speed))
  end
end

-- toggles and terms in the result
local c = ttail.case("canonical_ttail", { nspan = 6, htp_nspan = 8, nchord = 4 })
local Vc = { from = 80, to = 400, step = 10 }
local r = c:flutter{ method = "csir", rho = 1.225, V = Vc, floor = true, incidence = 3, quadratic = false,
  progress = false }
t:ok(r.method == "csir", "r.method is csir")
local s = tostring(r)
t:ok(s:find("quadratic=off", 1, true) and s:find("chordwise=on", 1, true) and s:find("terms=bc", 1, true)
  and s:find("htp=3deg", 1, true), "print(r): toggles and terms of csir", s)
local ra = c:flutter{ method = "aim", rho = 1.225, V = Vc, floor = true, incidence = 3, cv = 1, progress = false }
t:ok(ra.method == "aim" and tostring(ra):find("cv=1 terms=tilt,qvel,sideslip,quad", 1, true),
  "print(r): toggles and terms of aim")
t:raises(function() c:flutter{ method = "csir", rho = 1.225, V = Vc, cv = 2 } end, "'cv' applies to method",
  "cv only with aim")

-- flutter speed against HTP incidence (coarse mesh): not monotonic
for _, meth in ipairs{ "csir", "aim" } do
  local sp, line = {}, "#"
  for _, inc in ipairs{ -9, -6, -3, 0, 3, 6, 9 } do
    local rr = c:flutter{ method = meth, rho = 1.225, V = Vc, floor = true, incidence = inc, progress = false }
    sp[#sp + 1] = rr.speed or math.huge
    line = line .. (" %+d:%s"):format(inc, rr.speed and ("%.0f m/s %.2f Hz"):format(rr.speed, rr.frequency) or "stable")
  end
  local up, down = false, false
  for i = 2, #sp do
    if sp[i] > sp[i - 1] then up = true elseif sp[i] < sp[i - 1] then down = true end
  end
  t:ok(up and down, meth .. ": flutter speed not monotonic in HTP incidence (-9..+9 deg)")
  print(("# %s, floor on:%s"):format(meth, line:sub(2)))
end
-- paper 3.2.4: without chordwise forces and quadratic modes the flutter
-- mode switches to a much higher-frequency one below about -3 deg; with
-- chordwise forces it does not
local function f6(chord)
  local rr = c:flutter{ method = "csir", rho = 1.225, V = Vc, floor = true, incidence = -6, quadratic = false,
    chordwise = chord, progress = false }
  return rr.frequency or 0
end
local hi, lo = f6(false), f6(true)
t:ok(hi > 10, "csir, -6 deg, no hij, no Fx: a high-frequency flutter mode", hi)
t:ok(lo > 0 and lo < 3, "csir, -6 deg, no hij, with Fx: fin flutter (about 1.3 Hz)", lo)
print(("# csir -6 deg without quadratic modes: %.2f Hz without chordwise forces, %.2f Hz with"):format(hi, lo))
t:done()
