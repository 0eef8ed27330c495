-- T-tail terms against the UVLM: flutter speed and frequency of the
-- canonical T-tail (floor on) against HTP incidence for CSIR, AiM, CSIR
-- without quadratic modes and chordwise forces, and the linearised UVLM
-- (paper figure 5: CSIR and UVLM agree well at negative incidence, within
-- 10 % at +9 deg). Printed for comparison, not asserted. Arguments: fin
-- strips, HTP strips, chordwise boxes, modes (default 6 8 4 6).
local a = arg or {}
local mesh = { nspan = tonumber(a[1]) or 6, htp_nspan = tonumber(a[2]) or 8, nchord = tonumber(a[3]) or 4 }
local nmodes = tonumber(a[4]) or 6
local m = ttail.case("canonical_ttail", mesh)
local V = { from = 80, to = 400, step = 10 }
local function fmt(r)
  return r and r.speed and ("%6.1f m/s %5.2f Hz"):format(r.speed, r.frequency) or "      stable     "
end
print(("canonical T-tail, fin %dx%d, HTP %dx%d, floor on, %d modes"):format(mesh.nspan, mesh.nchord,
  mesh.htp_nspan, mesh.nchord, nmodes))
print("  inc   csir                aim                 csir (no hij, no Fx)  uvlm")
for _, inc in ipairs{ -9, -6, -3, 0, 3, 6, 9 } do
  local o = { rho = 1.225, V = V, floor = true, incidence = inc, progress = false, nmodes = nmodes }
  local function run(meth, extra)
    local p = {}
    for k, v in pairs(o) do p[k] = v end
    for k, v in pairs(extra or {}) do p[k] = v end
    p.method = meth
    local ok, r = pcall(m.flutter, m, p)
    return ok and r or nil
  end
  local u = run("uvlm", { V = { from = 100, to = 340, step = 20 } })
  print(("  %+3d  %s  %s  %s  %s"):format(inc, fmt(run("csir")), fmt(run("aim")),
    fmt(run("csir", { quadratic = false, chordwise = false })), fmt(u)))
end
