-- m:boundary against an independent sweep: csir, canonical_ttail at its
-- default mesh, floor on, without quadratic modes and chordwise forces
-- (paper figure 7: below about -3 deg the critical mode switches from the
-- 1.7 Hz fin-torsion branch to a 60.9 Hz branch; with the steady load in
-- the small-angle frame ttail's switch is at -6.9 deg), HTP incidence -9..+9.
-- Prints the number of flutter solves and the CPU time of both, the
-- largest difference of the curves and the switches.
local m = ttail.case("canonical_ttail")
local from, to, dp = tonumber(arg and arg[1]) or -9, tonumber(arg and arg[2]) or 9, 0.25
local flutter = { method = "csir", rho = 1.225, V = { from = 60, to = 320, step = 5 }, floor = true,
  quadratic = false, chordwise = false }

local c0 = os.clock()
local sweep = {}
for i = 0, math.floor((to - from) / dp + 0.5) do
  local o = {}
  for k, v in pairs(flutter) do o[k] = v end
  o.incidence, o.progress = from + i * dp, false
  local r = assert(m:flutter(o))
  sweep[#sweep + 1] = { param = o.incidence, speed = r.speed, frequency = r.frequency, mode = r.mode }
end
local t_sweep = os.clock() - c0

local o = { param = "incidence", from = from, to = to, switch_tol = 0.01 }
for k, v in pairs(flutter) do o[k] = v end
c0 = os.clock()
local b = assert(m:boundary(o))
local t_cont = os.clock() - c0
print(b)

local worst, where, nswitch, found = 0, nil, 0, 0
for i, s in ipairs(sweep) do
  local v = b:at(s.param)
  if v and s.speed then
    local e = math.abs(v - s.speed) / s.speed
    if e > worst then worst, where = e, s.param end
  end
  local n = sweep[i + 1]
  if n and n.mode ~= s.mode then
    nswitch = nswitch + 1
    for _, sw in ipairs(b.switches) do
      if sw.param >= math.min(s.param, n.param) and sw.param <= math.max(s.param, n.param) then found = found + 1 end
    end
    print(("sweep switch between %+.2f and %+.2f deg: mode %s -> %s"):format(s.param, n.param, s.mode, n.mode))
  end
end
print(("sweep (%.2f deg): %d flutter solves, %.1f s CPU"):format(dp, #sweep, t_sweep))
print(("continuation:     %d flutter solves (%d full), %.1f s CPU"):format(b.solves, b.full_solves, t_cont))
print(("largest difference %.3f %% (at %+.2f deg); switches in the sweep %d, found %d"):format(100 * worst,
  where or 0 / 0, nswitch, found))
local sw = b.switches[1]
print(("done when: every switch of the sweep found, below -3 deg: %s; within 0.5 %%: %s; at most half the solves: %s")
  :format((nswitch > 0 and found == nswitch and sw and sw.param < -3) and "yes" or "NO",
    worst <= 0.005 and "yes" or "NO", 2 * b.solves <= #sweep and "yes" or "NO"))
