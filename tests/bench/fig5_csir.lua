-- Bench: the paper's figure-5 sweep with CSIR on the canonical T-tail,
-- default mesh: HTP incidence -9..+9 deg step 1, floor on and off (38
-- flutter points), rho 1.225, V 60..320 step 5 (53 speeds), first call
-- included (a fresh model). Target: at most 5 s wall on 2 cores.
local method = (arg and arg[1]) or "csir"
local V = { from = 60, to = 320, step = 5 }
local a = ttail.rusage()
local m = ttail.case("canonical_ttail")
local rows = {}
for i, inc in ipairs((function() local l = {} for x = -9, 9 do l[#l + 1] = x end return l end)()) do
  rows[i] = { inc = inc }
  for _, floor in ipairs{ true, false } do
    local r = m:flutter{ method = method, rho = 1.225, V = V, floor = floor, incidence = inc, progress = false }
    rows[i][floor] = r.speed and ("%7.2f m/s %5.3f Hz"):format(r.speed, r.frequency) or "     stable      "
  end
end
local b = ttail.rusage()
print(("%s figure-5 sweep, canonical T-tail, default mesh, 53 speeds"):format(method))
print("  inc   floor on              floor off")
for _, r in ipairs(rows) do print(("  %+3d   %s   %s"):format(r.inc, r[true], r[false])) end
print(("38 flutter points: %.2f s wall, %.2f s cpu, peak memory %.0f MB (target %s s wall)"):format(
  b.wall - a.wall, b.cpu - a.cpu, b.maxrss / 2 ^ 20, method == "uvlm" and "30" or "5"))
