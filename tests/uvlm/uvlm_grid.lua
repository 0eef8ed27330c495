-- The UVLM over the full grid of the junction models (ttail-methods(7)
-- 5.9), on coarse meshes: the canonical T-tail at every HTP incidence and
-- every whole-tail angle of attack from -9 to +9 deg, the wind-tunnel
-- T-tail at every HTP incidence from -6 to +10 deg, 1 deg steps, floor on
-- and off, every junction: no error, no non-finite number, no lost root.
-- tests/bench/uvlm_junction.lua runs the same grid on the default meshes.
local t = require("ttail.tap").new()
local function finite(r)
  for _, c in ipairs(r.curves) do
    for i = 1, #c.g do
      local g, f = c.g[i], c.f[i]
      if not (g == g and f == f and math.abs(g) < math.huge and math.abs(f) < math.huge) then return false end
    end
  end
  return true
end
local can = ttail.case("canonical_ttail", { nchord = 4, nspan = 6, htp_nspan = 12 })
local wt = ttail.case("windtunnel_ttail", { nchord = 6, nspan = 6, htp_nspan = 5, htp_nchord = 5 })
local t0 = ttail.rusage().wall
for _, j in ipairs { "flat", "extend", "exact" } do
  for _, fl in ipairs { false, true } do
    local bad, runs = {}, 0
    local function try(m, o, what)
      o.method, o.junction, o.floor, o.wake, o.progress = "uvlm", j, fl, 4, false
      local r, e = m:flutter(o)
      runs = runs + 1
      if not r or not finite(r) or r.nonconverged > 0 then bad[#bad + 1] = what .. ": " .. (e or "non-finite or lost") end
    end
    for a = -9, 9 do
      try(can, { V = { from = 60, to = 320, step = 20 }, rho = 1.225, incidence = a }, ("canonical inc %+d"):format(a))
      try(can, { V = { from = 60, to = 320, step = 20 }, rho = 1.225, aoa = a }, ("canonical aoa %+d"):format(a))
    end
    for a = -6, 10 do
      try(wt, { V = { from = 10, to = 80, step = 5 }, rho = 1.0757, incidence = a }, ("wind tunnel inc %+d"):format(a))
    end
    t:ok(#bad == 0, ("%s junction, floor %s: %d runs, every one finite (%s)"):format(j, fl and "on" or "off", runs,
      #bad == 0 and "none failed" or table.concat(bad, "; ")))
  end
end
print(("# %.1f s wall"):format(ttail.rusage().wall - t0))
t:done()
