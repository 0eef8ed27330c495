-- UVLM flutter of the canonical T-tail at zero incidence, floor off:
-- 8 chordwise boxes, 12 fin strips, 24 HTP strips, 10-chord wake, a
-- 17-speed sweep with the crossing refined (target: under 5 s on 2 cores);
-- then 12 and 24 chordwise boxes (exact convection).
-- Assembly once per model (speed-independent non-dimensional form), then
-- per speed only the n x n modal eigenproblem with the wake eliminated in
-- the z/Laplace domain. Prints wall time and peak memory (VmHWM, the
-- getrusage ru_maxrss of the process on Linux).
local function peak()
  local f = io.open("/proc/self/status")
  if not f then return "n/a" end
  local s = f:read("a")
  f:close()
  local kb = s:match("VmHWM:%s*(%d+)")
  return kb and ("%.1f MB"):format(kb / 1024) or "n/a"
end
local function wall()
  local p = io.popen("date +%s.%N")
  local v = tonumber(p:read("l"))
  p:close()
  return v
end

local function sweep(m, conv)
  local t0, c0 = wall(), os.clock()
  local r = assert(m:flutter{ method = "uvlm", V = { from = 100, to = 260, step = 10 }, rho = 1.225, floor = false,
                                   wake = 10, convection = conv })
  print(("uvlm %-8s  17 speeds: flutter %.2f m/s %.4f Hz  wall %.2f s  cpu %.2f s  peak memory %s"):format(
    conv, r.speed, r.frequency, wall() - t0, os.clock() - c0, peak()))
end
local m = ttail.case("canonical_ttail", { nchord = 8, nspan = 12, htp_nspan = 24 })
print("8 chordwise boxes")
for _, conv in ipairs{ "exact", "discrete" } do sweep(m, conv) end
for _, M in ipairs{ 12, 24 } do
  print(("%d chordwise boxes"):format(M))
  sweep(ttail.case("canonical_ttail", { nchord = M, nspan = 12, htp_nspan = 24 }), "exact")
end
