-- Bench: canonical T-tail, standard DLM flutter with 3 modes, 12 reduced
-- frequencies and 60 speeds, AICs included (a fresh model, so nothing is
-- cached). Target: under 1 s.
local function wall()
  local p = io.popen("date +%s.%N")
  local s = p:read("l")
  p:close()
  return tonumber(s)
end

local t0, c0 = wall(), os.clock()
local m = ttail.case("canonical_ttail", { nspan = 12, htp_nspan = 16, nchord = 8 })
local kref = { 0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0 }
local r = m:flutter{ method = "dlm", solver = "pk", nmodes = 3, kref = kref, rho = 1.225,
                     V = { from = 5, to = 300, step = 5 }, floor = false, progress = false }
local t1, c1 = wall(), os.clock()
assert(r and r.speed, "no flutter found")
print(("canonical T-tail DLM p-k: 3 modes, %d k, %d speeds: flutter %.2f m/s %.3f Hz"):format(
  #kref, r.nV, r.speed, r.frequency))
print(("time %.3f s wall, %.3f s cpu (target < 1 s)"):format(t1 - t0, c1 - c0))
