-- Paper figure 4: the CSIR wind-tunnel T-tail (windtunnel_ttail): flutter
-- speed (a) against HTP incidence, -6..+10 deg, and (b) against the HTP
-- lift coefficient, for the standard DLM, AiM, CSIR and the UVLM (SHARP).
-- The measured points of the paper are not public (its figure only): the
-- statement compared is the trend. Run alone: ./ttail cases/paper/fig4.lua
local report = require("ttail.report")

local methods = { { "dlm", "Standard DLM" }, { "aim", "AiM" }, { "csir", "CSIR" }, { "uvlm", "SHARP (ttail uvlm)" } }

local function decreasing(rows, key)
  local last, n = nil, 0
  for _, r in ipairs(rows) do
    local v = r[key]
    if v then
      if last and v >= last then return false, n end
      last, n = v, n + 1
    end
  end
  return n >= 3, n
end

local function run(ctx)
  local m = ttail.case("windtunnel_ttail", ctx.mesh)
  local angles = ctx.quick and { -6, 0, 4, 10 } or { -6, -4, -2, 0, 2, 4, 6, 8, 10 }
  local V = { from = 20, to = 120, step = ctx.quick and 2 or 1 }
  local rows = {}
  for _, a in ipairs(angles) do
    local row = { incidence = a,
      CL = report.cl_htp(m, { "htp_left", "htp_right" }, { V = 40, rho = 1.0757, incidence = a }) }
    for _, mm in ipairs(methods) do
      local r = ctx:flutter(m, { method = mm[1], rho = 1.0757, V = V, nmodes = 3, damping = 0.021, incidence = a },
        ("%s %+g deg"):format(mm[1], a))
      row[mm[1]] = r and r.speed
      row[mm[1] .. "_ok"] = r ~= nil
      row[mm[1] .. "_f"] = r and r.frequency
      if r and r.CL_htp then row.CL = r.CL_htp end
    end
    rows[#rows + 1] = row
  end
  local header = { "incidence", "CL_htp", "dlm", "aim", "csir", "uvlm", "f_dlm", "f_aim", "f_csir", "f_uvlm" }
  local crow = {}
  for i, r in ipairs(rows) do
    crow[i] = { r.incidence, r.CL, r.dlm, r.aim, r.csir, r.uvlm, r.dlm_f, r.aim_f, r.csir_f, r.uvlm_f }
  end
  local csv = ctx:csv("fig4.csv", header, crow)
  local inc, cl = report.column(rows, "incidence"), report.column(rows, "CL")
  local sa, sb = {}, {}
  for i, mm in ipairs(methods) do
    local y = report.column(rows, mm[1])
    sa[i] = { x = inc, y = y, title = mm[2], dash = i == 1 and 2 or nil }
    sb[i] = { x = cl, y = y, title = mm[2], dash = i == 1 and 2 or nil }
  end
  local fig = ctx:figure("fig4.png", { size = { 1100, 420 }, panels = {
    { title = "(a)", xlabel = "HTP incidence [deg]", ylabel = "Flutter speed [m/s]", series = sa },
    { title = "(b)", xlabel = "HTP lift coefficient", ylabel = "Flutter speed [m/s]", series = sb } } })

  local checks = {}
  for _, mm in ipairs { "aim", "csir", "uvlm" } do
    local ok, n = decreasing(rows, mm)
    local line = {}
    for _, r in ipairs(rows) do
      line[#line + 1] = r[mm] and ("%.1f"):format(r[mm]) or r[mm .. "_ok"] and "stable" or "failed"
    end
    local c = { statement = ("%s: flutter speed falls as the HTP incidence rises (-6..+10 deg)"):format(mm),
      paper = "falls, as measured (30-60 m/s)", ttail = table.concat(line, " / ") .. " m/s", key = "wt_" .. mm }
    if n < 3 then
      c.verdict, c.reason = "gap", "the method failed at most incidences (see the failed calls)"
    else
      c.agree = ok
      if not ok then c.reason = "ttail's curve is not monotonic at this mesh: see the table" end
    end
    checks[#checks + 1] = c
  end
  local d = {}
  for _, r in ipairs(rows) do if r.dlm then d[#d + 1] = r.dlm end end
  local spread = #d > 1 and (math.max(table.unpack(d)) - math.min(table.unpack(d))) / d[1] or nil
  checks[#checks + 1] = { statement = "the standard DLM gives one speed for every incidence",
    paper = "no trim-load effect", ttail = spread and ("spread %.2f %% over the incidences"):format(100 * spread)
      or "failed", agree = spread ~= nil and spread < 1e-3,
    reason = spread and spread >= 1e-3 and
      "ttail's standard DLM rotates its boxes with the incidence (the geometry changes); the paper's has no means of incorporating the trim load"
      or nil, key = "wt_dlm" }
  return { setup = ("windtunnel_ttail (%s), rho 1.0757 kg/m3, 3 modes, 2.1 %% viscous damping, V %g..%g step %g m/s; "
      .. "CL_HTP from the steady VLM."):format(report.mesh_text(ctx.mesh), V.from, V.to, V.step),
    figures = { { file = fig, caption = "Figure 4: flutter speed (a) against HTP incidence, (b) against HTP lift coefficient" } },
    tables = { { caption = "Figure 4 data", header = header, rows = crow } }, csv = { csv }, checks = checks,
    data = rows }
end

return report.study({ name = "fig4", title = "Figure 4: wind-tunnel T-tail, flutter speed against incidence and CL_HTP",
  paper = "The measured flutter speed (30-60 m/s) falls as the HTP incidence rises from -6 to +10 deg, as "
    .. "expected of a conventional swept T-tail with fin torsion above fin bending; CSIR (within 6 %) and "
    .. "SHARP (2 %) follow it; the standard DLM has no trim-load effect (one speed). Against the HTP lift "
    .. "coefficient AiM, CSIR and SHARP agree closely with each other.",
  run = run }, ...)
