-- Agreement with a second open-source linear UVLM (SHARPy, preloaded
-- sweep B of validation/reference/sharpy_canonical_incidence.csv, floor
-- off; ttail-methods(7) 5.11): on SHARPy's structure (canonical_ttail with
-- htp_yaw = "roll": the HTP yaw inertia reduced to its roll part, fin
-- torsion 1.669 Hz), 12 chordwise boxes, the extend junction (SHARPy moves
-- its lattice with the HTP), a frozen wake (SHARPy's linearisation keeps
-- the wake's shape; ttail's default convects it, 5.2), discrete convection
-- and 8 modes, within 3 % at -9, 0 and +9 deg (+9 used to give no result).
-- SHARPy's lattice, like ttail's before te_loads, carries the loads of its
-- whole last ring and trailing-edge segment, a quarter box beyond the edge
-- (first order in the box chord, 5.2): te_loads = "lattice" reproduces it;
-- ttail's default is 8 % higher at 0 deg, near the converged limit.
-- Every incidence in 3 deg steps is in tests/bench/uvlm_junction.lua.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail", { htp_yaw = "roll", nchord = 12 })
local f = m:modes{ n = 3 }.frequency
t:near(f[1], 1.669, 0.001, "htp_yaw = roll: fin torsion 1.669 Hz (SHARPy's structure)")
t:near(f[2], 2.880, 0.001, "htp_yaw = roll: fin bending 2.880 Hz")
t:near(ttail.case("canonical_ttail"):modes{ n = 1 }.frequency[1], 1.635, 0.001,
  "default htp_yaw = full: fin torsion 1.635 Hz")
t:raises(function() ttail.case("canonical_ttail", { htp_yaw = "yaw" }) end, "htp_yaw",
  "htp_yaw: a choice")

local csv = (os.getenv("top_srcdir") or ".") .. "/../shared/validation/reference/sharpy_canonical_incidence.csv"
local fh = io.open(csv)
if not fh then
  t:skip("SHARPy sweep B", "no validation data at " .. csv)
  t:done()
  return
end
local ref = {}
fh:read("l")
for line in fh:lines() do
  local inc, lin, M, nf, nh, wake, U = line:match("^([^,]+),([^,]+),([^,]+),([^,]+),([^,]+),([^,]+),([^,]+)")
  if lin == "B" and tonumber(M) == 12 then ref[tonumber(inc)] = tonumber(U) end
end
fh:close()
for _, inc in ipairs{ -9, 0, 9 } do
  local r, e = m:flutter{ method = "uvlm", V = { from = 60, to = 320, step = 5 }, rho = 1.225,
    incidence = inc, floor = false, junction = "extend", convection = "discrete", nmodes = 8,
    wake_motion = "frozen", te_loads = "lattice" }
  t:ok(r and r.speed, ("%+d deg: a flutter point (%s)"):format(inc, r and "" or e))
  if r and r.speed then
    t:near(r.speed, ref[inc], 0.03, ("%+d deg: %.1f m/s within 3 %% of SHARPy's %.1f m/s"):format(inc,
      r.speed, ref[inc]))
  end
end
t:done()
