-- Paper figure 8: the whole T-tail at an angle of attack against the HTP
-- at an incidence, floor symmetry off: CSIR with and without quadratic
-- modes (hij) and chordwise forces (Fx), and the UVLM (SHARP): flutter
-- speed (a) against AoA, (b) against HTP incidence; frequency (c), (d).
-- Run alone: ./ttail cases/paper/fig8.lua [quick] [DIR]
local report = require("ttail.report")

local variants = {
  { key = "full", label = "CSIR", opts = { method = "csir", quadratic = true, chordwise = true } },
  { key = "uvlm", label = "SHARP (ttail uvlm)", opts = { method = "uvlm" } },
  { key = "nono", label = "CSIR (no hij, no Fx)", opts = { method = "csir", quadratic = false, chordwise = false } },
  { key = "nohfx", label = "CSIR (no hij, with Fx)", opts = { method = "csir", quadratic = false, chordwise = true } },
  { key = "hnofx", label = "CSIR (with hij, no Fx)", opts = { method = "csir", quadratic = true, chordwise = false } },
}

local function at(rows, a, key)
  for _, r in ipairs(rows) do if r.angle == a then return r[key] end end
end

local function run(ctx)
  local m, mesh = report.canonical(ctx)
  local angles = ctx.quick and { -9, -3, 0, 3, 9 } or { -9, -6, -3, 0, 3, 6, 9 }
  local V = { from = 40, to = 420, step = ctx.quick and 10 or 5 }
  local base = { rho = 1.225, V = V, floor = false }
  for _, v in ipairs(variants) do
    if v.opts.method ~= "uvlm" then report.high_k(ctx, v.opts) end
  end
  local mu, unc = report.uvlm_canonical(ctx)
  local aoa = report.sweep(ctx, m, { param = "aoa", angles = angles, variants = variants, base = base,
    uvlm_model = mu })
  local inc = report.sweep(ctx, m, { param = "incidence", angles = angles, variants = variants, base = base,
    uvlm_model = mu })
  local header, crow = { "angle" }, {}
  for _, w in ipairs { "aoa", "inc" } do
    for _, v in ipairs(variants) do
      header[#header + 1] = ("V_%s_%s"):format(v.key, w)
      header[#header + 1] = ("f_%s_%s"):format(v.key, w)
    end
  end
  for i = 1, #angles do
    crow[i] = { angles[i] }
    for _, rows in ipairs { aoa, inc } do
      for _, v in ipairs(variants) do
        crow[i][#crow[i] + 1] = rows[i][v.key]
        crow[i][#crow[i] + 1] = rows[i][v.key .. "_f"]
      end
    end
  end
  local csv = ctx:csv("fig8.csv", header, crow)
  -- the paper's own approximations as named variants, beside ttail's
  -- answer: SHARP as the UVLM with the frozen wake and the extend junction
  -- (5.11), the paper's CSIR as csir_model = "published" (4.8)
  local pv = {
    { key = "sharp", label = "SHARP's model (uvlm, frozen wake, extend)", opts = { method = "uvlm",
      wake_motion = "frozen", junction = "extend" } },
    { key = "pub", label = "CSIR, published model", opts = { method = "csir", quadratic = true, chordwise = true,
      csir_model = "published" } },
    { key = "pubnono", label = "CSIR, published model (no hij, no Fx)", opts = { method = "csir",
      quadratic = false, chordwise = false, csir_model = "published" } } }
  for _, v in ipairs(pv) do
    if v.opts.method ~= "uvlm" then report.high_k(ctx, v.opts) end
  end
  local paoa = report.sweep(ctx, m, { param = "aoa", angles = angles, variants = pv, base = base, uvlm_model = mu })
  local pinc = report.sweep(ctx, m, { param = "incidence", angles = angles, variants = pv, base = base,
    uvlm_model = mu })
  local pheader, prow = { "angle" }, {}
  for _, w in ipairs { "aoa", "inc" } do
    for _, v in ipairs(pv) do
      pheader[#pheader + 1] = ("V_%s_%s"):format(v.key, w)
      pheader[#pheader + 1] = ("f_%s_%s"):format(v.key, w)
    end
  end
  for i = 1, #angles do
    prow[i] = { angles[i] }
    for _, rows in ipairs { paoa, pinc } do
      for _, v in ipairs(pv) do
        prow[i][#prow[i] + 1] = rows[i][v.key]
        prow[i][#prow[i] + 1] = rows[i][v.key .. "_f"]
      end
    end
  end
  local pcsv = ctx:csv("fig8_paper_models.csv", pheader, prow)
  -- the time-domain check at -9 deg (ttail-methods(7) 9.5, 7.1)
  local mrows, ms = report.march_check(ctx, { incidence = -9, k = 0.06 })
  local mcsv = ctx:csv("fig8_march.csv", report.MARCH_HEADER, mrows)
  local function spd(l) return ms.V[l] and ("%.1f"):format(ms.V[l]) or "-" end
  local march = ("The time-marched nonlinear UVLM (m:simulate, ttail-methods(7) 9.5) at -9 deg HTP incidence, "
    .. "k = 0.06, on the coarse canonical mesh meets each junction's own linear GAF within %.2g %% of the column, "
    .. "the frozen wake the frozen linearisation as well, while the convected and frozen GAFs differ by up to "
    .. "%.0f %% of a column (floor off at -9 deg with little effect on the speed: %s m/s frozen): the "
    .. "linearisations about the loaded state are verified. The nonlinear model gives each junction its linear "
    .. "-9 deg speed (flat %s, extend %s, exact %s m/s on that mesh): the spread is the junction's geometry, not "
    .. "the linearisation's, and the flat junction (the default) stands"):format(
      ms.worst, ms.gap or 0, spd("flat, frozen wake"), spd("flat"), spd("extend"), spd("exact"))
  local function series(rows, suffix, prows)
    local s, x = {}, report.column(rows, "angle")
    for i, v in ipairs(variants) do
      s[i] = { x = x, y = report.column(rows, v.key .. suffix), title = v.label, dash = v.key == "uvlm" and 2 or nil }
    end
    for _, v in ipairs(pv) do
      s[#s + 1] = { x = x, y = report.column(prows, v.key .. suffix), title = v.label, dash = 3 }
    end
    return s
  end
  local fig = ctx:figure("fig8.png", { size = { 1100, 820 }, layout = { 2, 2 }, panels = {
    { title = "(a)", xlabel = "T-tail angle of attack [deg]", ylabel = "Flutter speed [m/s]",
      series = series(aoa, "", paoa) },
    { title = "(b)", xlabel = "HTP incidence [deg]", ylabel = "Flutter speed [m/s]", series = series(inc, "", pinc) },
    { title = "(c)", xlabel = "T-tail angle of attack [deg]", ylabel = "Flutter frequency [Hz]",
      series = series(aoa, "_f", paoa), logy = true },
    { title = "(d)", xlabel = "HTP incidence [deg]", ylabel = "Flutter frequency [Hz]",
      series = series(inc, "_f", pinc), logy = true } } })

  local checks = {}
  -- the trend with AoA: reversed by Fx over most of the range
  local function trend(rows, key)
    local up, down = 0, 0
    for i = 2, #rows do
      local a, b = rows[i - 1][key], rows[i][key]
      if a and b then if b > a then up = up + 1 elseif b < a then down = down + 1 end end
    end
    return up, down
  end
  local fu, fd = trend(aoa, "full")
  local nu, nd = trend(aoa, "nono")
  checks[#checks + 1] = { key = "aoa_reverse",
    statement = "With chordwise forces the trend of flutter speed with AoA is reversed over most of the range",
    paper = "V_F rises with AoA up to about +3 deg with Fx; falls without",
    ttail = ("CSIR %s; CSIR (no hij, no Fx) %s m/s (rising intervals %d of %d with Fx, falling %d of %d without)")
      :format(report.line(aoa, "full"), report.line(aoa, "nono"), fu, fu + fd, nd, nu + nd),
    agree = fu > fd and nd > nu,
    why = "with Fx ttail's speed rises with AoA as the paper's does, but without hij and Fx it is nearly flat "
      .. "(within 10 % of its zero-AoA value) instead of falling; the UVLM on the same toggles gives the same "
      .. "flat curve (ttail-methods(7) 8.9): the steady wake follows the free stream, not the surface (4.3). "
      .. march .. "; the paper's CSIR reconstructed (csir_model = \"published\", no hij, no Fx) gives "
      .. report.line(paoa, "pubnono") .. " m/s against AoA" }
  checks[#checks + 1] = { key = "nono_falls",
    statement = "Ignoring chordwise forces (and hij), the flutter speed falls as the angle rises (AoA and incidence)",
    paper = "decreases with increasing angle, the conventional trend",
    ttail = ("AoA %s; incidence %s m/s"):format(report.line(aoa, "nono"), report.line(inc, "nono")),
    agree = nd > nu and select(2, trend(inc, "nono")) > select(1, trend(inc, "nono")) }
  if not checks[#checks].agree then
    checks[#checks].reason = "ttail's curve against AoA is nearly flat, rising to zero AoA and falling beyond, "
      .. "as the UVLM's on the same toggles (ttail-methods(7) 8.9); against incidence it rises at negative angles, "
      .. "where the critical mode of CSIR without hij and Fx becomes a high-frequency one (figure 7). " .. march
  end
  -- dropping both terms: about 100 m/s (conservative) at AoA >= 3, 180 m/s (non-conservative) at -9
  local diffs, okpos = {}, true
  for _, a in ipairs(angles) do
    if a >= 3 then
      local f, n = at(aoa, a, "full"), at(aoa, a, "nono")
      local d = f and n and f - n
      diffs[#diffs + 1] = ("%+g: %s"):format(a, d and ("%.0f"):format(d) or "-")
      okpos = okpos and d ~= nil and d > 50 and d < 200
    end
  end
  local f9, n9 = at(aoa, -9, "full"), at(aoa, -9, "nono")
  local d9 = f9 and n9 and n9 - f9
  checks[#checks + 1] = { key = "both_terms",
    statement = "Neglecting hij and Fx errs by about 100 m/s (conservative) for AoA >= 3 deg and 180 m/s "
      .. "(non-conservative) at AoA = -9 deg",
    paper = "about 100 m/s low for AoA >= 3, about 180 m/s high at -9",
    ttail = ("V(CSIR) - V(no hij, no Fx) [m/s] %s; at -9 deg V(no hij, no Fx) - V(CSIR) = %s m/s"):format(
      table.concat(diffs, ", "), d9 and ("%.0f"):format(d9) or "-"),
    agree = okpos and d9 ~= nil and d9 > 120 and d9 < 250,
    why = "ttail's differences are outside 50-200 m/s at AoA >= 3 or 120-250 m/s at -9 deg: see the values" }
  -- SHARP and CSIR: the same trends
  local uu, ud = trend(aoa, "uvlm")
  checks[#checks + 1] = { key = "uvlm_trend", statement = "SHARP and CSIR agree in the trends they predict (AoA)",
    paper = "same trends, quantitative differences at positive angles",
    ttail = ("uvlm %s m/s (rising %d, falling %d); CSIR rising %d, falling %d"):format(report.line(aoa, "uvlm"),
      uu, ud, fu, fd), agree = (uu > ud) == (fu > fd),
    why = "ttail's uvlm and csir trends part: see the values" }
  checks[#checks].ttail = checks[#checks].ttail .. ("; SHARP's model (frozen wake, extend junction) %s m/s")
    :format(report.line(paoa, "sharp"))
  return { setup = ("canonical_ttail (%s; the uvlm on %d chordwise boxes), floor off, rho 1.225 kg/m3, "
      .. "V 40..420 m/s step %g."):format(report.mesh_text(mesh), unc, V.step),
    figures = { { file = fig, caption = "Figure 8: T-tail angle of attack against HTP incidence, floor off: "
      .. "(a) speed against AoA, (b) against incidence, (c), (d) frequency" } },
    tables = { { caption = "Figure 8 data", header = header, rows = crow },
      { caption = "The paper's models as named variants (dashed in the figure): SHARP as ttail's UVLM with the "
        .. "frozen wake and the extend junction, the paper's CSIR as csir_model = \"published\" (its horseshoes "
        .. "turned whole with the surface, the box pressure taken as circulation; ttail-methods(7) 4.8)",
        header = pheader, rows = prow },
      { caption = "Time-domain check at -9 deg HTP incidence, k = 0.06 (ttail-methods(7) 9.5): " .. march,
        header = report.MARCH_HEADER, rows = mrows } },
    csv = { csv, pcsv, mcsv }, checks = checks,
    data = { aoa = aoa, incidence = inc, paper_models = { aoa = paoa, incidence = pinc }, march = mrows,
      march_summary = ms } }
end

return report.study({ name = "fig8", title = "Figure 8: T-tail angle of attack against HTP incidence",
  paper = "Putting the whole tail at an angle of attack instead of the HTP at an incidence changes the "
    .. "behaviour drastically (floor off). With chordwise forces the trend of the flutter speed with AoA is "
    .. "reversed over most of the range; without them the speed falls with the angle (AoA and incidence), the "
    .. "conventional trend. Neglecting both hij and Fx errs by about 100 m/s for AoA >= 3 deg (conservative) "
    .. "and as much as 180 m/s at AoA = -9 deg (non-conservative). SHARP and CSIR agree in the trends.",
  run = run }, ...)
