-- Mesh and wake-length convergence of the UVLM flutter speed for the
-- canonical T-tail at zero incidence, floor off (12 fin strips, 24 HTP
-- strips). Both wake treatments: "discrete" (CFL-1 delay line, the
-- established discrete-time model) and "exact" (the same lattice with each
-- wake row delayed by its exact convection time, continuous time). The
-- observed order p comes from three meshes M, 2M, 4M:
-- p = log2(|V(M) - V(2M)| / |V(2M) - V(4M)|); V(inf) is the Richardson
-- extrapolation from the two finest meshes with that order.
local V = { from = 120, to = 260, step = 10 }
local function speed(nchord, conv, wake)
  local m = ttail.case("canonical_ttail", { nchord = nchord, nspan = 12, htp_nspan = 24 })
  local t0 = os.clock()
  local r = assert(m:_flutter_uvlm{ V = V, rho = 1.225, convection = conv, wake = wake or 10, floor = false })
  return r.speed, r.frequency, os.clock() - t0
end

local Ms = { 4, 8, 16, 32 }
for _, conv in ipairs{ "discrete", "exact" } do
  print(("convection = %s, wake 10 chords"):format(conv))
  print("  boxes   V [m/s]   f [Hz]   cpu [s]")
  local v = {}
  for i, M in ipairs(Ms) do
    local s, f, t = speed(M, conv)
    v[i] = s
    print(("  %5d  %8.2f  %7.4f  %7.2f"):format(M, s, f, t))
  end
  for i = 1, #Ms - 2 do
    local p = math.log(math.abs(v[i] - v[i + 1]) / math.abs(v[i + 1] - v[i + 2]), 2)
    local vinf = v[i + 2] + (v[i + 2] - v[i + 1]) / (2 ^ p - 1)
    print(("  order from %d/%d/%d boxes: p = %.2f, V(inf) = %.1f m/s"):format(Ms[i], Ms[i + 1], Ms[i + 2], p, vinf))
  end
end
print("wake length (exact convection, 8 boxes)")
print("  chords   V [m/s]   f [Hz]")
for _, w in ipairs{ 5, 10, 20, 40 } do
  local s, f = speed(8, "exact", w)
  print(("  %6g  %8.2f  %7.4f"):format(w, s, f))
end
