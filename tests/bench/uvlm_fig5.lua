-- The UVLM figure-5 sweep (issue target: at most 30 s wall on 2 cores):
-- canonical_ttail, default mesh, 19 HTP incidences from -9 to +9 deg,
-- floor on and off, 38 flutter points of 53 speeds (V 60 .. 320 step 5),
-- flat junction; first with the geometric part rebuilt every call
-- (cache = false), then kept with the model as by default. Prints wall
-- time, CPU time (os.clock: all threads) and peak memory.
local function wall() return ttail.rusage().wall end
local function peak() return ("%.1f MB"):format(ttail.rusage().maxrss / 2 ^ 20) end
for _, cache in ipairs{ false, true } do
  local m = ttail.case("canonical_ttail")
  local t0, c0, n, sum = wall(), os.clock(), 0, 0
  for _, fl in ipairs{ false, true } do
    for inc = -9, 9 do
      local r = assert(m:flutter{ method = "uvlm", V = { from = 60, to = 320, step = 5 }, rho = 1.225,
        incidence = inc, floor = fl, cache = cache, progress = false })
      n = n + 1
      sum = sum + (r.speed or 0)
    end
  end
  print(("uvlm figure 5, cache %-5s: %d points  wall %.1f s  cpu %.1f s  peak memory %s  (mean speed %.4f)"):format(
    tostring(cache), n, wall() - t0, os.clock() - c0, peak(), sum / n))
end
