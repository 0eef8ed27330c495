-- Bench: a 2,000-point Monte Carlo study of the canonical T-tail: CSIR
-- flutter at a random incidence (uniform, -3 to 3 deg), GJ, EI and mass
-- each uniform within +-5 %, on a coarse mesh (4 boxes per chord, 6 fin
-- and 8 HTP strips, 4 modes). Runs it with 1 and with 2 workers and prints
-- points per second (wall clock) and CPU per point (parent and workers).
-- Target: 2 workers at least 1.8 times the 1-worker rate, on a quiet
-- machine with 2 free cores; the load average is printed with the rates.
-- `ttail tests/bench/study.lua N` runs N points instead.
local n = math.tointeger(tonumber(arg and arg[1] or "")) or 2000
local s = ttail.study { name = "bench", case = "canonical_ttail",
  case_opts = { nchord = 4, nspan = 6, htp_nspan = 8 },
  flutter = { method = "csir", V = { from = 100, to = 300, step = 10 }, rho = 1.225, nmodes = 4 },
  random = { incidence = { "uniform", lo = -3, hi = 3 }, GJ_scale = { "uniform", lo = 0.95, hi = 1.05 },
    EI_scale = { "uniform", lo = 0.95, hi = 1.05 }, mass_scale = { "uniform", lo = 0.95, hi = 1.05 } },
  samples = n, seed = 2013 }

local function loadavg()
  local f = io.open("/proc/loadavg")
  local l = f and f:read("l") or "?"
  if f then f:close() end
  return l:match("^(%S+ %S+ %S+)") or l
end

local tmp = os.tmpname()
local rates, csv = {}, {}
for _, w in ipairs { 1, 2 } do
  local out = ("%s.%d.csv"):format(tmp, w)
  local load = loadavg()
  local r = s:run { output = out, workers = w, progress = false }
  rates[w] = r.rate
  local f = assert(io.open(out, "rb"))
  csv[w] = f:read("a")
  f:close()
  os.remove(out)
  print(("%d worker%s: %d points in %.2f s wall: %.1f points/s; CPU per point %.2f ms, %.3f ms of it in the parent (load before: %s)")
    :format(w, w > 1 and "s" or " ", r.ran, r.seconds, r.rate, 1e3 * r.cpu / r.ran, 1e3 * r.cpu_parent / r.ran, load))
end
os.remove(tmp)
local speedup = rates[2] / rates[1]
print(("speedup 2 workers / 1 worker: %.2f (target >= 1.8; load now %s, %d cores)"):format(speedup, loadavg(),
  math.tointeger(tonumber(io.popen("nproc"):read("l"))) or 0))
print(("identical CSV from 1 and 2 workers: %s"):format(csv[1] == csv[2] and "yes" or "NO"))
assert(csv[1] == csv[2], "the 1- and 2-worker CSVs differ")
