-- Paper figure 6: quadratic mode-shape components (hij) on and off, CSIR,
-- floor symmetry on, against HTP incidence: (a) flutter speed, (b)
-- frequency, (c) Re Q_ij without and (d) with quadratic modes at k = 0.1.
-- Run alone: ./ttail cases/paper/fig6.lua [quick] [DIR]
local report = require("ttail.report")

local variants = {
  { key = "noh", label = "CSIR (no hij)", opts = { method = "csir", quadratic = false } },
  { key = "full", label = "CSIR", opts = { method = "csir", quadratic = true } },
}

local function run(ctx)
  local m, mesh = report.canonical(ctx)
  local angles = ctx.quick and { -9, -3, 0, 3, 9 } or { -9, -6, -3, 0, 3, 6, 9 }
  local V = { from = 60, to = 360, step = ctx.quick and 10 or 5 }
  local rows = report.sweep(ctx, m, { param = "incidence", angles = angles, variants = variants,
    base = { rho = 1.225, V = V, floor = true } })
  local g = {}
  for _, q in ipairs { false, true } do
    g[q] = report.gafs(ctx, m, { param = "incidence", angles = angles, k = 0.1,
      base = { method = "csir", nmodes = 2, floor = true, quadratic = q } })
  end
  local header = { "incidence", "V_noh", "f_noh", "V_full", "f_full",
    "ReQ11_noh", "ReQ12_noh", "ReQ21_noh", "ReQ22_noh", "ReQ11", "ReQ12", "ReQ21", "ReQ22" }
  local crow = {}
  for i, r in ipairs(rows) do
    local a, b = g[false][i].re, g[true][i].re
    local function q(t, i1, j1) return t[i1] and t[i1][j1] end
    crow[i] = { r.angle, r.noh, r.noh_f, r.full, r.full_f, q(a, 1, 1), q(a, 1, 2), q(a, 2, 1), q(a, 2, 2),
      q(b, 1, 1), q(b, 1, 2), q(b, 2, 1), q(b, 2, 2) }
  end
  local csv = ctx:csv("fig6.csv", header, crow)
  local x = report.column(rows, "angle")
  local function pair(suffix)
    return { { x = x, y = report.column(rows, "noh" .. suffix), title = "CSIR (no hij)", dash = 2 },
      { x = x, y = report.column(rows, "full" .. suffix), title = "CSIR" } }
  end
  local fig = ctx:figure("fig6.png", { size = { 1100, 820 }, layout = { 2, 2 }, panels = {
    { title = "(a)", xlabel = "HTP incidence [deg]", ylabel = "Flutter speed [m/s]", series = pair("") },
    { title = "(b)", xlabel = "HTP incidence [deg]", ylabel = "Flutter frequency [Hz]", series = pair("_f") },
    { title = "(c) CSIR (no hij)", xlabel = "HTP incidence [deg]", ylabel = "Re(Qij)",
      series = report.gaf_series(g[false], "re", 2) },
    { title = "(d) CSIR", xlabel = "HTP incidence [deg]", ylabel = "Re(Qij)",
      series = report.gaf_series(g[true], "re", 2) } } })

  local checks = {}
  -- conservative on one side, non-conservative on the other
  local neg, pos, line = {}, {}, {}
  for _, r in ipairs(rows) do
    if r.noh and r.full and r.angle ~= 0 then
      local d = r.noh - r.full
      line[#line + 1] = ("%+g: %+.1f"):format(r.angle, d)
      if r.angle < 0 then neg[#neg + 1] = d else pos[#pos + 1] = d end
    end
  end
  local function sign_of(t)
    local s
    for _, d in ipairs(t) do
      local x = d > 0 and 1 or -1
      if s and s ~= x then return 0 end
      s = x
    end
    return s or 0
  end
  local sn, sp = sign_of(neg), sign_of(pos)
  checks[#checks + 1] = { key = "quadratic_sides",
    statement = "Omitting quadratic modes is conservative on one side of zero incidence and non-conservative on the other",
    paper = "conservative or non-conservative depending on the sign of the incidence",
    ttail = "V(no hij) - V(CSIR) [m/s] " .. table.concat(line, ", "),
    agree = sn ~= 0 and sp ~= 0 and sn ~= sp, side_negative = sn, side_positive = sp,
    reason = not (sn ~= 0 and sp ~= 0 and sn ~= sp) and "the sign of the difference does not split at zero" or nil }
  -- Re(Q22) is the term hij changes most; its slope is reduced by hij
  local change = { 0, 0, 0, 0 }
  for i = 1, #rows do
    local a, b = g[false][i].re, g[true][i].re
    if a[2] and b[2] then
      local n = 0
      for i1 = 1, 2 do for j1 = 1, 2 do
        n = n + 1
        change[n] = math.max(change[n], math.abs(a[i1][j1] - b[i1][j1]))
      end end
    end
  end
  local most = 1
  for n = 2, 4 do if change[n] > change[most] then most = n end end
  local names = { "Q11", "Q12", "Q21", "Q22" }
  checks[#checks + 1] = { key = "quadratic_q22", statement = "The quadratic modes change mostly Re(Q22)",
    paper = "the difference is mostly in Re(Q22)",
    ttail = ("largest change |dRe Q|: Q11 %.3g, Q12 %.3g, Q21 %.3g, Q22 %.3g"):format(table.unpack(change)),
    agree = most == 4, reason = most ~= 4 and ("ttail's largest change is in Re(%s)"):format(names[most]) or nil }
  local function q22(t)
    local xs, ys = {}, {}
    for i, r in ipairs(t) do xs[i], ys[i] = r.angle, r.re[2] and r.re[2][2] or 0 / 0 end
    return report.slope(xs, ys)
  end
  local s0, s1 = q22(g[false]), q22(g[true])
  checks[#checks + 1] = { key = "quadratic_slope",
    statement = "Without hij an upward load raises Re(Q22); hij reduce the slope significantly",
    paper = "positive slope without hij, much smaller with", ttail = ("slope of Re(Q22) per deg: no hij %s, CSIR %s")
      :format(s0 and ("%.4g"):format(s0) or "-", s1 and ("%.4g"):format(s1) or "-"),
    agree = s0 ~= nil and s1 ~= nil and s0 > 0 and math.abs(s1) < math.abs(s0),
    why = "ttail's slopes do not follow the statement: see the values" }
  return { setup = ("canonical_ttail (%s), floor on, rho 1.225 kg/m3, V 60..360 m/s step %g; GAFs of the first "
      .. "two modes (fin torsion, fin bending) at k = 0.1."):format(report.mesh_text(mesh), V.step),
    figures = { { file = fig, caption = "Figure 6: influence of quadratic modes: (a) speed, (b) frequency, "
      .. "(c) Re Q_ij without, (d) with quadratic mode shapes, k = 0.1" } },
    tables = { { caption = "Figure 6 data", header = header, rows = crow } }, csv = { csv }, checks = checks,
    data = rows }
end

return report.study({ name = "fig6", title = "Figure 6: quadratic mode shapes",
  paper = "The effect of the quadratic mode components hij is significant and, most importantly, neglecting "
    .. "them is conservative or non-conservative depending on the sign of the HTP incidence. They change mostly "
    .. "Re(Q22) (positive is softening): without hij an upward trim load raises Re(Q22), as the load rotates "
    .. "with the HTP's lateral displacement; hij reduce this slope significantly; the flutter-speed curve "
    .. "rotates but keeps its general appearance.",
  run = run }, ...)
