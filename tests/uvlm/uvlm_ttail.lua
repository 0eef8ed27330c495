-- UVLM flutter of the canonical T-tail at zero incidence on its default
-- mesh (8 chordwise boxes, 12 fin strips, 24 HTP strips, 10-chord wake,
-- exact convection). The UVLM converges at second order in the box chord
-- (ttail-methods(7) 5.2, 5.14): the default mesh is within 2.5 % of the
-- converged limit of this model (about 205.5 m/s floor off, 187 m/s floor
-- on, where the UVLM and the quartic DLM meet), and 16 chordwise boxes
-- change it by under 0.5 %. At zero incidence the HTP carries no steady
-- load, so the UVLM also meets the standard DLM of the same mesh, within
-- 3 %, and exact and discrete convection agree. The paper's Table 2 (SHARP
-- 178 m/s floor on, 195 m/s floor off, 1.80 Hz) lies about 5 % below that
-- limit: its UVLM mesh is not given, and a UVLM that loads the lattice a
-- quarter box beyond the trailing edge (te_loads = "lattice", first order)
-- is 11 % low on 8 boxes.
local t = require("ttail.tap").new()

local m = ttail.case("canonical_ttail")
local fine = ttail.case("canonical_ttail", { nchord = 16, nspan = 12, htp_nspan = 24 })
local V = { from = 120, to = 260, step = 10 }

local function uvlm(o, model)
  o.method = "uvlm"
  return (model or m):flutter(o)
end

local on = uvlm{ V = V, rho = 1.225, floor = true }
local off = uvlm{ V = V, rho = 1.225, floor = false }
print(("# UVLM, default mesh: floor on %.2f m/s %.4f Hz; floor off %.2f m/s %.4f Hz"):format(on.speed,
  on.frequency, off.speed, off.frequency))
t:ok(on.mesh:find("fin 12x8", 1, true) and on.mesh:find("htp 24x8", 1, true), "the default mesh", on.mesh)
t:near(off.speed, 205.5, 0.025, "floor off: within 2.5 % of the converged limit, 205.5 m/s")
t:near(on.speed, 187, 0.025, "floor on: within 2.5 % of the converged limit, 187 m/s")
t:near(on.speed, 178, 0.05, "floor on: within 5 % of the paper's SHARP, 178 m/s")
t:near(off.frequency, 1.80, 0.05, "floor off: frequency within 5 % of 1.80 Hz")
t:near(on.frequency, 1.80, 0.05, "floor on: frequency within 5 % of 1.80 Hz")
t:ok(off.speed / on.speed > 1.05 and off.speed / on.speed < 1.15, "the floor lowers the speed by about 10 %",
  off.speed / on.speed)
t:ok(on.mode == 1 and on.points[1].converged and on.points[1].kind == "flutter",
  "fin torsion (mode 1) flutters; refined crossing converged")
t:ok(on.method == "uvlm" and on.solver == "eig", "result names method and solver")
local s = tostring(on)
t:ok(s:find("floor=on", 1, true) and s:find("fin", 1, true) and s:find("wake", 1, true),
  "print(r): toggles and mesh", s)

-- the mesh: 16 chordwise boxes; the standard DLM of the same model (zero
-- incidence: no steady load)
for _, fl in ipairs{ true, false } do
  local d = m:flutter{ method = "dlm", V = V, rho = 1.225, floor = fl, nmodes = 6 }
  local u = fl and on or off
  local u16 = uvlm({ V = V, rho = 1.225, floor = fl }, fine)
  print(("# floor %s: DLM %.2f m/s %.4f Hz; UVLM %.2f (8 boxes), %.2f (16)"):format(fl and "on" or "off",
    d.speed, d.frequency, u.speed, u16.speed))
  t:near(u.speed, u16.speed, 0.005, ("floor %s: 8 and 16 chordwise boxes within 0.5 %%"):format(fl and "on" or "off"))
  t:near(u.speed, d.speed, 0.03, ("floor %s: the UVLM within 3 %% of the DLM"):format(fl and "on" or "off"))
end

-- the lattice's loads a quarter box beyond the trailing edge: first order
local lat = uvlm{ V = V, rho = 1.225, floor = false, te_loads = "lattice" }
print(("# te_loads = lattice: %.2f m/s"):format(lat.speed))
t:ok(lat.speed < 0.92 * off.speed and lat.toggles:find("te_loads=lattice", 1, true),
  "te_loads = lattice: the first-order lattice 8 % low or more, named in the toggles", lat.speed, lat.toggles)
t:raises(function() uvlm{ V = V, te_loads = "edge" } end,
  "m:flutter: option 'te_loads' must be \"lattice\" or \"surface\" %(got \"edge\"%)", "an unknown te_loads named")

local dis = uvlm{ V = V, rho = 1.225, floor = false, convection = "discrete" }
print(("# discrete-time wake: %.2f m/s %.4f Hz"):format(dis.speed, dis.frequency))
t:near(dis.speed, off.speed, 1e-3, "discrete and exact convection agree within 0.1 %")
t:done()
