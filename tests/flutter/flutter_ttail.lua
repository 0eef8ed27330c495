-- Canonical T-tail, standard DLM, zero incidence (paper
-- Table 2): floor symmetry on about 180 m/s, off about 199 m/s, about
-- 1.8 Hz, each within 5 %; p-k, K, KE, g and British p-k agree within 1 %;
-- the defaults (nmodes, reduced frequencies) are converged, and 3 modes
-- instead of 6 move the speed by about 2 %.
local t = require("ttail.tap").new()

-- the reference mesh: fin 12 x 8 boxes, HTP 16 x 8
local m = ttail.case("canonical_ttail", { nspan = 12, htp_nspan = 16, nchord = 8 })
local V = { from = 100, to = 300, step = 5 }

local on = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = true }
t:near(on.speed, 180, 0.05, "floor on: flutter speed about 180 m/s")
t:near(on.frequency, 1.80, 0.05, "floor on: frequency about 1.80 Hz")
local off = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = false }
t:near(off.speed, 199, 0.05, "floor off: flutter speed about 199 m/s")
t:near(off.frequency, 1.78, 0.05, "floor off: frequency about 1.78 Hz")
t:ok(off.speed / on.speed > 1.05 and off.speed / on.speed < 1.15, "the floor lowers the speed by about 10 %",
  off.speed / on.speed)
print(("# floor on %.2f m/s %.4f Hz; floor off %.2f m/s %.4f Hz"):format(on.speed, on.frequency,
  off.speed, off.frequency))
t:ok(on.mode == 1 and on.points[1].converged, "fin torsion (mode 1) flutters; converged point")

for _, solver in ipairs{ "k", "ke", "g", "pkb" } do
  local r = m:flutter{ method = "dlm", rho = 1.225, V = V, floor = true, solver = solver }
  t:near(r.speed, on.speed, 0.01, solver .. " agrees with p-k within 1 %")
  t:near(r.frequency, on.frequency, 0.01, solver .. ": same frequency within 1 %")
end

-- convergence of the defaults (6 modes, 12 reduced frequencies, linear)
local r3 = m:flutter{ rho = 1.225, V = V, floor = true, nmodes = 3 }
local shift = r3.speed / on.speed - 1
t:ok(shift > 0.01 and shift < 0.03, "3 modes instead of 6 move the speed by about 2 %", shift)
local r10 = m:flutter{ rho = 1.225, V = V, floor = true, nmodes = 10 }
t:near(r10.speed, on.speed, 0.002, "10 modes: the default 6 are converged")
local dense = {}
for i = 0, 50 do dense[#dense + 1] = 0.004 * i end
for _, k in ipairs{ 0.25, 0.3, 0.4, 0.5, 0.7, 1.0 } do dense[#dense + 1] = k end
local rk = m:flutter{ rho = 1.225, V = V, floor = true, kref = dense, interp = "spline" }
t:near(rk.speed, on.speed, 0.002, "57 reduced frequencies, spline: the default list is converged")

-- the reference mesh is within 2 % of one twice as fine spanwise (the
-- spanwise convergence is slow: 6 x 4 + 8 x 4 boxes give 4 % less)
local fine = ttail.case("canonical_ttail", { nspan = 24, htp_nspan = 32, nchord = 8 })
local rf = fine:flutter{ rho = 1.225, V = { from = 150, to = 220, step = 5 }, floor = true }
t:near(on.speed, rf.speed, 0.02, "mesh: 12x8 + 16x8 boxes within 2 % of 24x8 + 32x8")
print(("# mesh: %.2f m/s with 24x8 + 32x8 boxes"):format(rf.speed))

-- the result names its method, toggles and mesh
local s = tostring(on)
t:ok(s:find("method dlm", 1, true) and s:find("floor=on", 1, true) and s:find("boxes", 1, true),
  "print(r): method, toggles and mesh", s)
t:ok(on.method == "dlm" and on.solver == "pk" and on.rho == 1.225, "r.method, r.solver, r.rho")

-- session toggles are the defaults
ttail.options.floor = true
local rs = m:flutter{ rho = 1.225, V = V }
t:near(rs.speed, on.speed, 1e-12, "floor defaults to ttail.options.floor")
ttail.options.floor = false

-- altitude through the ISA: sea level is rho = 1.225
local ra = m:flutter{ altitude = 0, V = V, floor = true }
t:near(ra.speed, on.speed, 1e-4, "altitude = 0 gives the sea-level result")

-- misuse named
t:raises(function() m:flutter{ rho = 1.225, V = V, nmodes = 1000 } end, "option 'nmodes' = 1000",
  "nmodes above those computed")
t:raises(function() m:flutter{ rho = 1.225, V = {} } end, "'V': empty speed list", "empty speed list")
t:raises(function() m:flutter{ rho = -1, V = V } end, "m:flutter: option 'rho' must be in %[1e%-06, 10000%] kg/m3 %(got %-1%)", "rho <= 0")
t:raises(function() m:flutter{ rho = 1.225, V = V, method = "xyz" } end, "unknown method 'xyz' %(available: dlm",
  "unknown method lists the available ones")
-- the UVLM returns the same result type
local ru = m:flutter{ method = "uvlm", rho = 1.225, V = { 150, 190 }, floor = true }
t:ok(getmetatable(ru) == getmetatable(on) and ru.method == "uvlm" and #ru.curves > 0,
  "method uvlm: a ttail.flutter result")
t:raises(function() m:flutter{ rho = 1.225, V = V, method = "xyz" } end,
  "m:flutter: unknown method 'xyz' %(available: dlm, aim, csir, uvlm%)", "unknown method lists all four")
t:raises(function() m:flutter{ method = "uvlm", rho = 1.225, V = V, solver = "pk" } end,
  "m:flutter: option 'solver' must be \"eig\" %(got \"pk\"%)", "the UVLM's solver named")
t:raises(function() m:flutter{ rho = 1.225, V = V, incidence = { tail = 2 } } end, "unknown surface 'tail'",
  "unknown surface in incidence")
t:done()
