-- Paper figure 7: chordwise forces (Fx), floor symmetry on, against HTP
-- incidence: AiM, CSIR (no hij, no Fx), CSIR (no hij, with Fx) and CSIR:
-- (a) flutter speed, (b) frequency, Im Q_ij / k at k = 0.1 (c) without
-- quadratic modes and chordwise forces (with AiM's) and (d) without
-- quadratic modes, with chordwise forces. The switch of the critical mode
-- of CSIR (no hij, no Fx) is located by m:boundary (continuation).
-- Run alone: ./ttail cases/paper/fig7.lua [quick] [DIR]
local report = require("ttail.report")

local variants = {
  { key = "nono", label = "CSIR (no hij, no Fx)", opts = { method = "csir", quadratic = false, chordwise = false } },
  { key = "aim", label = "AiM (no hij, no Fx)", opts = { method = "aim", quadratic = false, chordwise = false } },
  { key = "nofx", label = "CSIR (no hij, with Fx)", opts = { method = "csir", quadratic = false, chordwise = true } },
  { key = "full", label = "CSIR", opts = { method = "csir", quadratic = true, chordwise = true } },
}

local function run(ctx)
  local m, mesh = report.canonical(ctx)
  local angles = ctx.quick and { -9, -6, -3, 0, 3, 9 } or { -9, -6, -3, 0, 3, 6, 9 }
  local V = { from = 60, to = 360, step = ctx.quick and 10 or 5 }
  local base = report.high_k(ctx, { rho = 1.225, V = V, floor = true })
  local rows = report.sweep(ctx, m, { param = "incidence", angles = angles, variants = variants, base = base })
  -- the boundary of CSIR (no hij, no Fx) by continuation from 0 to -9 deg
  local bopts = { param = "incidence", from = 0, to = -9, switch_tol = 0.02, method = "csir", quadratic = false,
    chordwise = false }
  for k, v in pairs(base) do bopts[k] = v end
  local ok, b, berr = pcall(m.boundary, m, bopts)
  if not ok or not b then
    ctx.failures[#ctx.failures + 1] = "m:boundary: " .. tostring(ok and berr or b)
    b = nil
  else
    ctx.solves = ctx.solves + b.solves
    ctx.cpu = ctx.cpu + b.cpu
  end
  local g = {}
  for _, v in ipairs { { "nono", "csir", false }, { "aim", "aim", false }, { "nofx", "csir", true } } do
    g[v[1]] = report.gafs(ctx, m, { param = "incidence", angles = angles, k = 0.1,
      base = { method = v[2], nmodes = 2, floor = true, quadratic = false, chordwise = v[3] } })
  end
  -- the paper's CSIR reconstructed (csir_model = "published", ttail-methods(7) 4.8) beside ttail's
  local pv = {
    { key = "pubnono", label = "CSIR published model (no hij, no Fx)", opts = { method = "csir", quadratic = false,
      chordwise = false, csir_model = "published" } },
    { key = "pub", label = "CSIR published model", opts = { method = "csir", quadratic = true, chordwise = true,
      csir_model = "published" } } }
  local prows = report.sweep(ctx, m, { param = "incidence", angles = angles, variants = pv, base = base })
  local pheader, pcrow = { "incidence" }, {}
  for _, v in ipairs(pv) do pheader[#pheader + 1] = "V_" .. v.key; pheader[#pheader + 1] = "f_" .. v.key end
  for i, r in ipairs(prows) do
    pcrow[i] = { r.angle }
    for _, v in ipairs(pv) do pcrow[i][#pcrow[i] + 1] = r[v.key]; pcrow[i][#pcrow[i] + 1] = r[v.key .. "_f"] end
  end
  local pswitch
  for i = 2, #prows do
    local a, b = prows[i - 1], prows[i]
    if a.pubnono_f and b.pubnono_f and a.pubnono_f > 10 * b.pubnono_f then pswitch = { a.angle, b.angle } end
  end
  local header, crow = { "incidence" }, {}
  for _, v in ipairs(variants) do header[#header + 1] = "V_" .. v.key; header[#header + 1] = "f_" .. v.key end
  for i, r in ipairs(rows) do
    crow[i] = { r.angle }
    for _, v in ipairs(variants) do crow[i][#crow[i] + 1] = r[v.key]; crow[i][#crow[i] + 1] = r[v.key .. "_f"] end
  end
  local csv = { ctx:csv("fig7.csv", header, crow), ctx:csv("fig7_paper_models.csv", pheader, pcrow) }
  if b then
    b:write(ctx.dir .. "/fig7_boundary.csv")
    csv[#csv + 1] = "fig7_boundary.csv"
  end
  local x = report.column(rows, "angle")
  local sv, sf = {}, {}
  for i, v in ipairs(variants) do
    sv[i] = { x = x, y = report.column(rows, v.key), title = v.label }
    sf[i] = { x = x, y = report.column(rows, v.key .. "_f"), title = v.label }
  end
  for _, v in ipairs(pv) do
    sv[#sv + 1] = { x = x, y = report.column(prows, v.key), title = v.label, dash = 3 }
    sf[#sf + 1] = { x = x, y = report.column(prows, v.key .. "_f"), title = v.label, dash = 3 }
  end
  local vlines, labels = {}, {}
  if b then
    local bx, bv, bf = {}, {}, {}
    for i, q in ipairs(b.points) do bx[i], bv[i], bf[i] = q.param, q.speed, q.frequency end
    sv[#sv + 1] = { x = bx, y = bv, title = "CSIR (no hij, no Fx), continuation", with = "points", pt = 1 }
    sf[#sf + 1] = { x = bx, y = bf, title = "CSIR (no hij, no Fx), continuation", with = "points", pt = 1 }
    for _, sw in ipairs(b.switches) do
      vlines[#vlines + 1] = sw.param
      labels[#labels + 1] = { x = sw.param, text = ("switch %.2f deg"):format(sw.param) }
    end
  end
  local ci = report.gaf_series(g.nono, "imk", 2, " CSIR (no hij, no Fx)")
  for _, s in ipairs(report.gaf_series(g.aim, "imk", 2, " AiM")) do s.dash = 2; ci[#ci + 1] = s end
  local fig = ctx:figure("fig7.png", { size = { 1100, 820 }, layout = { 2, 2 }, panels = {
    { title = "(a)", xlabel = "HTP incidence [deg]", ylabel = "Flutter speed [m/s]", series = sv, vlines = vlines,
      labels = labels },
    { title = "(b)", xlabel = "HTP incidence [deg]", ylabel = "Flutter frequency [Hz]", series = sf, vlines = vlines,
      logy = true },
    { title = "(c) CSIR (no hij, no Fx) and AiM", xlabel = "HTP incidence [deg]", ylabel = "Im(Qij)/k", series = ci },
    { title = "(d) CSIR (no hij, with Fx)", xlabel = "HTP incidence [deg]", ylabel = "Im(Qij)/k",
      series = report.gaf_series(g.nofx, "imk", 2) } } })

  local checks = {}
  -- without Fx: a much higher flutter frequency below about -3 deg
  local f0
  for _, r in ipairs(rows) do if r.angle == 0 then f0 = r.nono_f end end
  local jump, nojump = true, true
  for _, r in ipairs(rows) do
    if r.angle < -3 then jump = jump and f0 ~= nil and r.nono_f ~= nil and r.nono_f > 10 * f0 end
    if r.angle >= -3 then jump = jump and r.nono_f ~= nil and r.nono_f < 5 end
    for _, k in ipairs { "nofx", "full" } do nojump = nojump and r[k .. "_f"] ~= nil and r[k .. "_f"] < 5 end
  end
  local sw = b and b.switches[1]
  checks[#checks + 1] = { key = "fx_switch",
    statement = "Without chordwise forces the flutter mode switches to a much higher frequency below about -3 deg",
    paper = "below -3 deg the fluttering mode switches to a much-higher-frequency one",
    ttail = ("f_F (no hij, no Fx) [Hz] %s; continuation: %s"):format(report.line(rows, "nono_f", "%.3g"),
      sw and ("switch at %.2f deg from mode %d (%.3g Hz, %.1f m/s) to mode %d (%.3g Hz, %.1f m/s)"):format(sw.param,
        sw.from_mode, sw.from_frequency or 0, sw.from_speed or 0, sw.to_mode or -1, sw.to_frequency or 0,
        sw.to_speed or 0) or "no switch found"),
    agree = jump and sw ~= nil and sw.param < -3 and sw.param > -9, switch = sw,
    why = "ttail's switch is below -7 deg rather than -3: the steady wake follows the free stream from the "
      .. "moving trailing edge (ttail-methods(7) 4.3, 5.2), which keeps the low-frequency mode critical to lower "
      .. "incidence; the UVLM with a frozen wake (SHARPy's linearisation) switches already at -3 deg, and so "
      .. "did ttail's earlier CSIR, whose steady horseshoes turned whole with the surface (8.9). The "
      .. "time-marched nonlinear UVLM (9.5, and figure 8's time-domain check at -9 deg) meets the convected "
      .. "linearisation with its wake shed from the moving trailing edge and the frozen one with the frozen "
      .. "wake, the two GAFs differing by what the linearisations differ by: within potential flow the "
      .. "convected wake is the model's own small-amplitude limit. The paper's CSIR reconstructed (csir_model = "
      .. "\"published\": horseshoes turned whole, box pressure as circulation, 4.8) gives f_F [Hz] "
      .. report.line(prows, "pubnono_f", "%.3g") .. (pswitch and (", switching between %+g and %+g deg"):format(
        pswitch[1], pswitch[2]) or ", no switch") .. " (fig7_paper_models.csv)" }
  checks[#checks + 1] = { key = "fx_noswitch", statement = "With chordwise forces the switch does not occur",
    paper = "no switch with Fx", ttail = ("f_F [Hz] no hij with Fx %s; CSIR %s"):format(
      report.line(rows, "nofx_f", "%.3g"), report.line(rows, "full_f", "%.3g")), agree = nojump,
    why = "in ttail CSIR without hij but with Fx also ends on the high-frequency mode at the most negative "
      .. "incidence (the margin between the two branches is small there and depends on the mesh); the full CSIR, "
      .. "with hij and Fx, keeps the low-frequency mode at every incidence, as the paper says" }
  -- AiM against CSIR (no hij, no Fx)
  local worst = 0
  for _, r in ipairs(rows) do
    if r.aim and r.nono and r.nono_f and r.nono_f < 5 then worst = math.max(worst, math.abs(r.aim - r.nono) / r.nono) end
  end
  checks[#checks + 1] = { key = "aim_nono",
    statement = "AiM and CSIR (no hij, no Fx) agree reasonably well in flutter speed",
    paper = "reasonable agreement, some disagreement persists",
    ttail = ("largest difference %.1f %% where both flutter in the low-frequency mode"):format(100 * worst),
    agree = worst <= report.AGREE, why = "AiM (ttail-methods(7) 4.2) lacks CSIR's enhanced boundary condition; see the values" }
  local gq = 0
  local gmax = 0
  for i = 1, #rows do
    local a, c = g.aim[i].imk, g.nono[i].imk
    if a[2] and c[2] then
      for i1 = 1, 2 do for j1 = 1, 2 do
        gq = math.max(gq, math.abs(a[i1][j1] - c[i1][j1]))
        gmax = math.max(gmax, math.abs(c[i1][j1]))
      end end
    end
  end
  checks[#checks + 1] = { key = "aim_gaf", statement = "AiM and CSIR (no hij, no Fx) GAFs agree very well overall",
    paper = "only minor differences in Q21 and Q22",
    ttail = ("largest |d Im(Q)/k| %.3g, %.1f %% of the largest term"):format(gq, gmax > 0 and 100 * gq / gmax or 0),
    agree = gmax > 0 and gq / gmax < 0.1,
    why = "AiM's terms (ttail-methods(7) 4.2) are appended to the DLM while CSIR builds them into the lattice; "
      .. "their difference in Im Q is larger than the paper's 'minor' at this mesh" }
  return { setup = ("canonical_ttail (%s), floor on, rho 1.225 kg/m3, V 60..360 m/s step %g; the continuation "
      .. "(m:boundary, 0 to -9 deg) took %s flutter solves."):format(report.mesh_text(mesh), V.step,
      b and tostring(b.solves) or "-"),
    figures = { { file = fig, caption = "Figure 7: influence of chordwise forces: (a) speed, (b) frequency (log "
      .. "scale; the dashed line is the switch located by continuation), (c) Im Q_ij / k without quadratic modes "
      .. "and chordwise forces, (d) without quadratic modes, with chordwise forces, k = 0.1" } },
    tables = { { caption = "Figure 7 data", header = header, rows = crow },
      { caption = "The paper's CSIR as a named variant (dashed in the figure): csir_model = \"published\", its "
        .. "horseshoes turned whole with the surface and the box pressure taken as circulation (ttail-methods(7) "
        .. "4.8)", header = pheader, rows = pcrow } }, csv = csv, checks = checks,
    data = rows, boundary = b, paper_models = prows }
end

return report.study({ name = "fig7", title = "Figure 7: chordwise forces",
  paper = "Without chordwise forces and quadratic modes AiM and CSIR agree reasonably well; their GAFs agree "
    .. "very well (minor differences in Q21, Q22). Chordwise forces change the flutter-speed curve completely: "
    .. "without them the behaviour at negative incidence is not smooth, and below -3 deg the fluttering mode "
    .. "switches to a much-higher-frequency one; with them it does not, though the GAFs hardly differ.",
  run = run }, ...)
