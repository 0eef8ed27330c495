-- Mesh and wake-length convergence of the UVLM flutter speed for the
-- canonical T-tail at zero incidence, floor off (12 fin strips, 24 HTP
-- strips, 10-chord wake). Two wake treatments on the same lattice:
--   discrete: CFL-1 delay line (wake row m carries the trailing-edge
--             circulation of m+1 steps ago), backward-difference dGamma/dt,
--             Newmark structure: the established discrete-time model;
--   exact:    continuous time, each wake row delayed by the convection time
--             to its centre ((m + 3/4) box chords behind the trailing edge).
-- For each triple of meshes the local order p = log2(dV(M/2, M) / dV(M, 2M)).
-- Limits: the discrete scheme by Richardson extrapolation with its local
-- order on the finest triple; the exact scheme by fitting V = Vinf + a/M +
-- b/sqrt(M) to its three finest meshes (its row-centre delay leaves, besides
-- the 1/M error, a small one of order sqrt(1/M) from the trailing-edge near
-- wake, so its local order overstates the asymptotic one). The errors are
-- against the mean of the two limits.
local V = { from = 120, to = 260, step = 10 }
local function speed(nchord, conv, wake)
  local m = ttail.case("canonical_ttail", { nchord = nchord, nspan = 12, htp_nspan = 24 })
  local t0 = os.clock()
  local r = assert(m:flutter{ method = "uvlm", V = V, rho = 1.225, convection = conv, wake = wake or 10, floor = false })
  return r.speed, r.frequency, os.clock() - t0
end
local function fit(M, v)
  -- solve for Vinf, a, b through the last three points
  local n = #M
  local A, y = {}, {}
  for i = 1, 3 do
    local m = M[n - 3 + i]
    A[i] = { 1, 1 / m, 1 / math.sqrt(m) }
    y[i] = v[n - 3 + i]
  end
  for c = 1, 3 do
    for r = c + 1, 3 do
      local f = A[r][c] / A[c][c]
      for k = c, 3 do A[r][k] = A[r][k] - f * A[c][k] end
      y[r] = y[r] - f * y[c]
    end
  end
  local x = {}
  for r = 3, 1, -1 do
    local s = y[r]
    for k = r + 1, 3 do s = s - A[r][k] * x[k] end
    x[r] = s / A[r][r]
  end
  return x[1]
end

local Ms = { 4, 8, 16, 32 }
local res = {}
for _, conv in ipairs{ "discrete", "exact" } do
  local v, f, t = {}, {}, {}
  for i, M in ipairs(Ms) do v[i], f[i], t[i] = speed(M, conv) end
  local n = #Ms
  local p = math.log(math.abs(v[n - 2] - v[n - 1]) / math.abs(v[n - 1] - v[n]), 2)
  local rich = v[n] + (v[n] - v[n - 1]) / (2 ^ p - 1)
  res[conv] = { v = v, f = f, t = t, inf = conv == "discrete" and rich or fit(Ms, v) }
end
local inf = 0.5 * (res.discrete.inf + res.exact.inf)
print(("limit estimates: discrete %.1f m/s, exact %.1f m/s; reference %.1f m/s"):format(res.discrete.inf,
  res.exact.inf, inf))
for _, conv in ipairs{ "discrete", "exact" } do
  local r = res[conv]
  print(("convection = %s, wake 10 chords"):format(conv))
  print("  boxes   V [m/s]   f [Hz]   error    local p   cpu [s]")
  for i, M in ipairs(Ms) do
    local p = ""
    if i >= 3 then
      p = ("%6.2f"):format(math.log(math.abs(r.v[i - 2] - r.v[i - 1]) / math.abs(r.v[i - 1] - r.v[i]), 2))
    end
    print(("  %5d  %8.2f  %7.4f  %+6.1f %%  %7s  %7.2f"):format(M, r.v[i], r.f[i], 100 * (r.v[i] / inf - 1), p, r.t[i]))
  end
end
print("wake length (exact convection, 8 boxes)")
print("  chords   V [m/s]   f [Hz]")
for _, w in ipairs{ 5, 10, 20, 40 } do
  local s, f = speed(8, "exact", w)
  print(("  %6g  %8.2f  %7.4f"):format(w, s, f))
end
