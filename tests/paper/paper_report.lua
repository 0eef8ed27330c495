-- The paper report: cases/paper/all.lua's studies in quick mode (coarse
-- mesh, few angles: the full run is `make paper`) into a fresh folder;
-- every image there and non-empty, index.html showing each and a verdict
-- per statement, a headless Chromium screenshot of the page; and the
-- paper's statements about trends, each asserted against what ttail
-- computes here (where ttail disagrees with the paper, the report says so
-- with its reason, and this test asserts ttail's own result).
local t = require("ttail.tap").new()
local report = require("ttail.report")

local top = os.getenv("top_srcdir") or ttail.srcdir
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. dir))
local function cleanup() os.execute("rm -rf '" .. dir .. "'") end

local run = report.run_all { dir = top .. "/cases/paper", out = dir, quick = true }
local S = {}
for _, s in ipairs(run.sections) do S[s.name] = s end
print(("# quick run: %d solves, %.0f s CPU, %d s wall"):format(run.solves, run.cpu, run.wall))

-- ---- the report folder ----
local names = {}
for _, n in ipairs(report.ORDER) do names[#names + 1] = n end
t:ok(#run.sections == #names, ("every study ran (%d)"):format(#run.sections))
local f = io.open(dir .. "/index.html")
local html = f and f:read("a") or ""
if f then f:close() end
t:ok(#html > 1000 and html:find("</html>", 1, true), "index.html written")
local function size(path)
  local g = io.open(path, "rb")
  if not g then return 0 end
  local n = g:seek("end")
  g:close()
  return n
end
local have_gnuplot = ttail.gnuplot() ~= nil
local nimg = 0
for _, s in ipairs(run.sections) do
  t:ok(s.checks and #s.checks > 0 and s.paper and #s.paper > 50, s.name .. ": the paper's statement and checks")
  for _, c in ipairs(s.checks or {}) do
    local v = c.verdict or (c.agree and "agree" or "disagree")
    if v ~= "agree" and not c.reason then
      t:ok(false, ("%s: '%s' is %s and gives no reason"):format(s.name, c.statement, v))
    end
  end
  for _, fig in ipairs(s.figures or {}) do
    if have_gnuplot then
      t:ok(fig.file and size(dir .. "/" .. fig.file) > 5000, ("%s: image %s non-empty"):format(s.name,
        tostring(fig.file)), fig.error)
      t:ok(fig.file and html:find('<img src="' .. fig.file .. '"', 1, true), ("%s: index.html shows %s"):format(s.name,
        tostring(fig.file)))
      nimg = nimg + 1
    end
  end
  for _, c in ipairs(s.csv or {}) do
    t:ok(size(dir .. "/" .. c) > 20, ("%s: %s written"):format(s.name, c))
  end
  t:ok(html:find('<section id="' .. s.name .. '">', 1, true), s.name .. ": a section of index.html")
end
if not have_gnuplot then t:skip("the images", "gnuplot not installed") end
t:ok(not have_gnuplot or nimg >= 9, ("the figures: 8 of the paper and Table 2's (%d images)"):format(nimg))

-- headless Chromium
local chromium
for _, c in ipairs { os.getenv("CHROMIUM") or "", "/usr/bin/chromium", "/usr/bin/chromium-browser" } do
  if c ~= "" and size(c) > 0 then chromium = c break end
end
if not chromium then
  t:skip("Chromium screenshot of index.html", "chromium not installed (Debian package chromium)")
else
  local shot = dir .. "/screenshot.png"
  local cmd = ("HOME=%s timeout 120 %s --headless --no-sandbox --disable-gpu --hide-scrollbars "
    .. "--screenshot=%s --window-size=1280,3000 file://%s/index.html >/dev/null 2>&1"):format(dir, chromium, shot, dir)
  os.execute(cmd)
  local g = io.open(shot, "rb")
  local head = g and g:read(24) or ""
  if g then g:close() end
  t:ok(head:sub(1, 8) == "\137PNG\r\n\26\n", "Chromium wrote a PNG screenshot of index.html")
  local w = #head == 24 and string.unpack(">I4", head, 17) or 0
  local h = #head == 24 and string.unpack(">I4", head, 21) or 0
  t:ok(w == 1280 and h == 3000, ("the screenshot is 1280 x 3000 (%d x %d)"):format(w, h))
  t:ok(size(shot) > 50000, ("the screenshot shows the page (%d bytes)"):format(size(shot)))
end

-- ---- the paper's statements, against ttail's own results ----
local function check(study, key)
  for _, c in ipairs(S[study] and S[study].checks or {}) do if c.key == key then return c end end
  return {}
end
local function verdict(c) return c.verdict or (c.agree and "agree" or "disagree") end

-- Table 2 / figure 5: the floor lowers the speed by about 10 % ...
t:ok(check("table2", "floor_drop").agree, "table 2: floor symmetry lowers every method's speed by 5-15 %",
  check("table2", "floor_drop").ttail)
local rows5 = S.fig5.data
local lower, drop_neg, drop_pos = true, true, true
for _, r in ipairs(rows5) do
  for _, mm in ipairs { "csir", "uvlm" } do
    local on, off = r[mm .. "_on"], r[mm .. "_off"]
    lower = lower and on ~= nil and off ~= nil and on < off
    -- csir 9 % at zero and negative incidence; the uvlm's floor effect grows
    -- to 18-20 % at -9 deg (the report says so)
    local lo = mm == "csir" and 0.85 or 0.78
    if on and off and r.angle <= 0 then drop_neg = drop_neg and on / off > lo and on / off < 0.93 end
    if on and off and r.angle == 9 then drop_pos = drop_pos and on / off > 0.95 end
  end
end
t:ok(lower, "figure 5: the floor lowers the speed at every incidence, csir and uvlm")
t:ok(drop_neg, "figure 5: by 7-15 % (csir) and 7-22 % (uvlm) at zero and negative incidence (the paper: about 10 %)")
t:ok(drop_pos and verdict(check("fig5", "floor_csir")) == "disagree" and check("fig5", "floor_csir").reason,
  "figure 5, ttail against the paper: at +9 deg the floor lowers the speed by under 5 %, and the report says so")
-- ... csir's speed against incidence is not monotonic
t:ok(check("fig5", "nonmono_csir_on").agree and check("fig5", "nonmono_csir_off").agree,
  "figure 5: csir's flutter speed is not monotonic in HTP incidence, floor on and off")
-- figure 6: omitting hij is conservative on one side, non-conservative on the other
local q = check("fig6", "quadratic_sides")
t:ok(q.agree and q.side_negative == 1 and q.side_positive == -1,
  "figure 6: without hij the speed is higher at negative incidence (non-conservative), lower at positive", q.ttail)
t:ok(check("fig6", "quadratic_q22").agree and check("fig6", "quadratic_slope").agree,
  "figure 6: hij change mostly Re(Q22) and reduce its slope")
-- figure 7: the switch without chordwise forces, none with them
local sw = check("fig7", "fx_switch")
t:ok(sw.switch and sw.switch.param < -6 and sw.switch.param > -9 and sw.switch.to_frequency > 50
  and verdict(sw) == "disagree" and sw.why:find("frozen", 1, true),
  "figure 7: without hij and Fx the critical mode switches to a ~60 Hz mode between -9 and -6 deg "
  .. "(the paper: below -3), and the report says why", sw.ttail)
local full_low = true
for _, r in ipairs(S.fig7.data) do full_low = full_low and r.full_f ~= nil and r.full_f < 5 end
t:ok(full_low, "figure 7: with hij and Fx (CSIR) the flutter mode stays the low-frequency one at every incidence")
-- figure 8: the AoA trend reversed by Fx; the error of dropping both terms
local rises, flat = true, true
for _, r in ipairs(S.fig8.data.aoa) do
  if r.angle <= 3 then
    for _, q in ipairs(S.fig8.data.aoa) do if q.angle < r.angle then rises = rises and q.full < r.full end end
  end
end
local n0
for _, r in ipairs(S.fig8.data.aoa) do if r.angle == 0 then n0 = r.nono end end
for _, r in ipairs(S.fig8.data.aoa) do flat = flat and n0 and math.abs(r.nono / n0 - 1) < 0.10 end
t:ok(rises and flat and verdict(check("fig8", "aoa_reverse")) == "disagree" and check("fig8", "aoa_reverse").why,
  "figure 8: with chordwise forces the speed rises with AoA up to +3 deg, without hij and Fx it is flat "
  .. "within 10 % (the paper: falls), and the report says why", check("fig8", "aoa_reverse").ttail)
local a8 = {}
for _, r in ipairs(S.fig8.data.aoa) do a8[r.angle] = r end
local e3, e9, em9 = a8[3].full - a8[3].nono, a8[9].full - a8[9].nono, a8[-9].nono - a8[-9].full
t:ok(e3 > 60 and e3 < 160 and e9 > 40 and e9 < 160,
  ("figure 8: dropping hij and Fx is conservative by about 100 m/s at AoA >= 3 (%.0f, %.0f m/s)"):format(e3, e9))
t:ok(em9 > 100 and em9 < 250, ("figure 8: and non-conservative at AoA = -9 deg (%.0f m/s; the paper 180)"):format(em9))
-- figure 4: on the wind-tunnel model the speed falls with incidence
for _, mm in ipairs { "aim", "csir", "uvlm" } do
  local c = check("fig4", "wt_" .. mm)
  if verdict(c) == "gap" then
    t:ok(#S.fig4.failures > 0 and c.reason, ("figure 4: %s failed and is reported as a gap"):format(mm), c.ttail)
  else
    t:ok(c.agree, ("figure 4: %s's flutter speed falls with HTP incidence"):format(mm), c.ttail)
  end
end
-- figure 9: the slope ratios beside the paper's
local r12, r21 = S.fig9.data.r12, S.fig9.data.r21
t:ok(r21 and math.abs(r21 / 1.98 - 1) < 0.15, ("figure 9: Im(Q21)/k slope halved for AoA (%.2f; paper 1.98)"):format(r21 or 0))
t:ok(r12 and r12 > 2.4 and r12 < 3.4 and verdict(check("fig9", "ratio_q12")) == "disagree",
  ("figure 9: Im(Q12)/k slope ratio %.2f, below the paper's 4.24, reported as a disagreement"):format(r12 or 0))
cleanup()
t:done()
