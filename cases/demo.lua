-- The default study run by ./quickstart: the canonical T-tail of Murua et
-- al. (IFASD 2013) at zero incidence. Its in-vacuo modes, then the standard
-- doublet-lattice flutter point with and without floor symmetry (paper
-- Table 2: about 180 and 199 m/s at 1.8 Hz), and the V-g diagram in the
-- terminal when gnuplot is installed.
print(("ttail %s: canonical T-tail, zero incidence"):format(ttail.version))

local m = ttail.case("canonical_ttail")
print(m)
print(m:modes{ n = 6 })

local results = {}
for _, floor in ipairs{ false, true } do
  local r = assert(m:flutter{ method = "dlm", solver = "pk", V = { from = 100, to = 260, step = 5 },
                              rho = 1.225, floor = floor })
  results[#results + 1] = r
  print(r)
end

print("summary (paper Table 2: floor off 199 m/s 1.78 Hz, floor on 180 m/s 1.80 Hz)")
for i, r in ipairs(results) do
  print(("  floor %-3s  %s"):format(i == 1 and "off" or "on",
    r.speed and ("%.1f m/s at %.3f Hz (k = %.4f, mode %d)"):format(r.speed, r.frequency, r.k, r.mode)
      or "stable in the range"))
end

local ok, err = pcall(function() return results[1]:plot{ kind = "vg", term = "dumb" } end)
if not ok then print("(no V-g plot: " .. tostring(err) .. ")") end
return m
