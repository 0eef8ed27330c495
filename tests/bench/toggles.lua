-- Bench: a toggle table on the canonical T-tail, default mesh, floor on,
-- rho 1.225, V 60..320 step 5: 7 angles (-9..+9 deg step 3) as HTP
-- incidence and as aoa, times 5 variants (csir with quadratic and
-- chordwise on/off, and aim): 70 flutter points, first call included.
local V = { from = 60, to = 320, step = 5 }
local variants = {
  { "csir", { quadratic = true, chordwise = true }, "csir" },
  { "csir", { quadratic = false, chordwise = true }, "csir -quad" },
  { "csir", { quadratic = true, chordwise = false }, "csir -chord" },
  { "csir", { quadratic = false, chordwise = false }, "csir -both" },
  { "aim", {}, "aim" } }
local a = ttail.rusage()
local m = ttail.case("canonical_ttail")
local lines = {}
for _, what in ipairs{ "incidence", "aoa" } do
  local head = ("%-10s"):format(what)
  for _, v in ipairs(variants) do head = head .. ("%12s"):format(v[3]) end
  lines[#lines + 1] = head
  for ang = -9, 9, 3 do
    local l = ("%+5d deg  "):format(ang)
    for _, v in ipairs(variants) do
      local o = { method = v[1], rho = 1.225, V = V, floor = true, progress = false, [what] = ang }
      for k, x in pairs(v[2]) do o[k] = x end
      local r = m:flutter(o)
      l = l .. (r.speed and ("%8.1f m/s"):format(r.speed) or "      stable")
    end
    lines[#lines + 1] = l
  end
end
local b = ttail.rusage()
print("flutter speed, canonical T-tail, default mesh, floor on, 53 speeds")
for _, l in ipairs(lines) do print(l) end
print(("70 flutter points: %.2f s wall, %.2f s cpu, peak memory %.0f MB"):format(b.wall - a.wall,
  b.cpu - a.cpu, b.maxrss / 2 ^ 20))
