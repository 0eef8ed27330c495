-- Wall-clock time of one DLM AIC (parabolic, M = 0, k_red = 0.5) for about
-- 200, 640 and 1000 boxes: assembly of A = D0 + D1 + D2, and the inversion
-- Qjj = -A^-1 (LAPACK). PanelAero (vectorised Python, the same kernel)
-- needs 1.2 to 1.6 s for 640 boxes on 2 cores; the target is 20 times
-- faster (< 60 ms). Best of several runs. The previous matrices are
-- collected before each run so their memory is reused: first touches of
-- fresh pages cost about 25 ms per 6.5 MB on some virtual machines, which
-- would otherwise dominate the measurement.
local function wing(ns, nc)
  local m = ttail.model{ bref = 0.5 }
  m:surface{ "wing", le = { { 0, -1, 0 }, { 0, 1, 0 } }, chord = { 1, 1 }, nspan = ns, nchord = nc }
  return m
end
print(("OMP_NUM_THREADS=%s"):format(os.getenv("OMP_NUM_THREADS") or "(default)"))
for _, c in ipairs{ { 20, 10 }, { 40, 16 }, { 50, 20 } } do
  local m = wing(c[1], c[2])
  local ta, ti, tv = math.huge, math.huge, math.huge
  for _ = 1, 6 do
    collectgarbage("collect")
    local _, info = m:aic{ k = 0.5 }
    ta, ti = math.min(ta, info.assembly), math.min(ti, info.inversion)
  end
  for _ = 1, 6 do
    collectgarbage("collect")
    local _, i0 = m:aic{ k = 0, matrix = "A" }
    tv = math.min(tv, i0.assembly)
  end
  print(("%5d boxes: assembly %6.1f ms (steady VLM part alone %5.1f ms), inversion %6.1f ms, total %6.1f ms"):format(
    c[1] * c[2], 1e3 * ta, 1e3 * tv, 1e3 * ti, 1e3 * (ta + ti)))
end
