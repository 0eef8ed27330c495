-- ttail.plot and the gnuplot session: PNG/SVG files, dumb text, gnuplot
-- errors as Lua errors, missing gnuplot, timeouts, option checking.
local t = require("ttail.tap").new()

local vg = {
  title = "V-g test", xlabel = "V [m/s]", ylabel = "g",
  series = {
    { x = { 0, 2, 4, 6, 8, 10 }, y = { -0.1, -0.08, -0.04, 0.0, 0.03, 0.06 }, title = "mode 1", with = "linespoints" },
    { x = { 0, 2, 4, 6, 8, 10 }, y = { -0.2, -0.18, 0 / 0, -0.12, -0.11, -0.1 }, title = "mode 2" },
  },
  hlines = { 0 }, labels = { { x = 6, y = 0, text = "flutter" } },
  xrange = { 0, 10 },
}
local function with(extra)
  local o = {}
  for k, v in pairs(vg) do o[k] = v end
  for k, v in pairs(extra) do o[k] = v end
  return o
end

-- Needs no gnuplot: a program that does not exist.
t:raises(function() ttail.plot(with{ program = "/nonexistent/gnuplot" }) end,
  "^[^\n]*ttail.plot: gnuplot not found: install gnuplot or set GNUPLOT", "missing gnuplot: clear message")
local g0, msg = ttail.gnuplot{ program = "/nonexistent/gnuplot" }
t:ok(g0 == nil and msg:match("gnuplot not found"), "ttail.gnuplot returns nil, message without gnuplot")

-- Option errors come before gnuplot is started, so they need no gnuplot.
t:raises(function() ttail.plot(with{ colour = "red" }) end, "ttail.plot: unknown option 'colour'", "strict options")
t:raises(function() ttail.plot(with{ term = "gif" }) end, "option 'term' must be dumb, png, svg or window", "bad term")
t:raises(function() ttail.plot(with{ title = 3 }) end, "option 'title' must be a string", "title type")
t:raises(function() ttail.plot(with{ size = { 0, 10 } }) end, "option 'size' must be", "bad size")
t:raises(function() ttail.plot(with{ xrange = { "a", 1 } }) end, "option 'xrange' must be {a, b}", "bad range")
t:raises(function() ttail.plot(with{ series = {} }) end, "option 'series' must be a non%-empty list", "no series")
t:raises(function()
  ttail.plot(with{ series = { vg.series[1], { x = { 1, 2 }, y = { 1, 2, 3 } } } })
end, "ttail.plot: series 2: x has 2 values, y has 3", "x/y length mismatch names the series")
t:raises(function() ttail.plot(with{ series = { { y = { 1, "b" } } } }) end, "series 1 y%[2%] is not a number", "non-number data")
t:raises(function() ttail.plot(with{ series = { { y = { 1 }, with = "bars" } } }) end,
  "series 1: option 'with' must be lines, points or linespoints", "bad with")
t:raises(function() ttail.plot(with{ series = { { y = { 1 }, style = "x" } } }) end,
  "series 1: unknown option 'style'", "strict series options")
t:raises(function() ttail.plot(with{ series = { { y = { 1 }, z = { 1 } }, { y = { 2 } } } }) end,
  "either every series has z", "2-D and 3-D mixed")
t:raises(function() ttail.plot(with{ labels = { { x = 1, text = "a" } } }) end, "label 1 needs x, y and text", "label fields")
t:raises(function() ttail.plot(with{ commands = { 3 } }) end, "option 'commands'%[1%] must be a string", "commands type")
t:raises(function() ttail.plot(with{ output = "plot.gif" }) end, "cannot tell the terminal from 'plot.gif'", "unknown extension")
t:raises(function() ttail.plot(with{ term = "window", output = "a.png" }) end, "writes no file", "window with output")
t:raises(function() ttail.plot(with{ term = "png" }) end, "term 'png' needs option 'output'", "png without output")

local probe = ttail.gnuplot()
if not probe then
  t:skip("gnuplot plots", "gnuplot not installed")
  t:done()
  return
end
probe:close()

local base = os.tmpname()
os.remove(base)

-- PNG: signature and IHDR size.
local png = base .. ".png"
local ret = ttail.plot(with{ output = png, size = { 500, 300 } })
t:ok(ret == png, "png: returns the output path")
local f = io.open(png, "rb")
local data = f and f:read("a") or ""
if f then f:close() end
t:ok(data:sub(1, 8) == "\x89PNG\r\n\x1a\n", "png: signature")
local w, h = 0, 0
if #data >= 24 and data:sub(13, 16) == "IHDR" then w, h = string.unpack(">I4I4", data, 17) end
t:ok(w == 500 and h == 300, ("png: IHDR is 500x300 (got %dx%d)"):format(w, h))
os.remove(png)

-- PNG chosen from the extension with term given explicitly too.
local png2 = base .. "-b.png"
ttail.plot(with{ term = "png", output = png2 })
f = io.open(png2, "rb")
data = f and f:read(24) or ""
if f then f:close() end
w, h = 0, 0
if #data >= 24 then w, h = string.unpack(">I4I4", data, 17) end
t:ok(w == 640 and h == 480, "png: default size 640x480")
os.remove(png2)

-- SVG.
local svg = base .. ".svg"
ttail.plot(with{ output = svg, size = { 400, 250 } })
f = io.open(svg, "r")
data = f and f:read("a") or ""
if f then f:close() end
t:ok(data:find("<svg", 1, true) and data:find('width="400"', 1, true) and data:find("V-g test", 1, true),
  "svg: written with the size and the title")
os.remove(svg)

-- Dumb text: title, axis label, ticks, size.
local text = ttail.plot(with{ term = "dumb", size = { 79, 24 }, print = false })
t:ok(type(text) == "string" and text:find("V-g test", 1, true), "dumb: the title is in the text")
t:ok(text:find("V [m/s]", 1, true), "dumb: the x label is in the text")
-- The tick labels: the line under the bottom border (the key is below them).
local last, below = "", false
for line in text:gmatch("[^\n]+") do
  if below then last, below = line, false end
  if line:find("%+%-%-%-+%+$") then below = true end
end
t:ok(last:find("%f[%d]0%f[%D]") and last:find("%f[%d]10%f[%D]"), "dumb: x ticks 0 and 10 along the axis", last)
t:ok(text:find("mode 1", 1, true) > text:find("V [m/s]", 1, true), "dumb: the key is below the plot, off the data")
t:ok(text:find("%-0%.1") and text:find("%f[%d]0%.05"), "dumb: y ticks -0.1 and 0.05", text)
local maxw, nl = 0, 0
for line in (text .. "\n"):gmatch("([^\n]*)\n") do
  maxw = math.max(maxw, #line)
  nl = nl + 1
end
t:ok(maxw <= 79 and nl <= 24 and nl >= 18, ("dumb: fits 79x24 (%dx%d)"):format(maxw, nl))
t:ok(not text:find("SYNC", 1, true) and not text:find("\f", 1, true), "dumb: no handshake or form feed in the text")

-- Printed unless print = false (io.write swapped to capture it).
local printed = {}
local saved = io.write
io.write = function(...) for _, s in ipairs({ ... }) do printed[#printed + 1] = s end end
local ok, r2 = pcall(ttail.plot, with{ term = "dumb" })
io.write = saved
t:ok(ok and table.concat(printed):find("V-g test", 1, true) and r2 == nil,
  "dumb: printed once and nothing returned (the REPL echoes nothing)", tostring(r2))

-- Headless (stdout is not a terminal under make check): dumb by default.
printed = {}
io.write = function(...) for _, s in ipairs({ ... }) do printed[#printed + 1] = s end end
ok, r2 = pcall(ttail.plot, { series = { { y = { 1, 4, 9 } } }, title = "headless" })
io.write = saved
t:ok(ok and table.concat(printed):find("headless", 1, true), "no term, no output, no terminal: dumb", tostring(r2))

-- 3-D.
ok, r2 = pcall(ttail.plot, { series = { { x = { 0, 1, 2 }, y = { 0, 1, 0 }, z = { 0, 0.5, 1 }, title = "fin" } },
  term = "dumb", print = false, title = "splot test" })
t:ok(ok and r2:find("splot test", 1, true), "z present: a 3-D plot", tostring(r2))

-- gnuplot errors become Lua errors with gnuplot's message.
t:raises(function() ttail.plot(with{ term = "dumb", print = false, commands = { "set nosuchoption" } }) end,
  "ttail.plot: gnuplot: Unrecognized option", "a gnuplot error is a Lua error with gnuplot's message")
t:raises(function() ttail.plot(with{ output = "/nonexistent-dir/x.png" }) end,
  "ttail.plot: gnuplot: cannot open output '/nonexistent%-dir/x.png': ", "an unwritable output is reported by gnuplot")
text = ttail.plot(with{ term = "dumb", print = false, commands = { "set grid" } })
t:ok(text:find("V-g test", 1, true), "commands: raw lines are sent before the plot")

-- The session: datablock gaps, errors that do not end the session.
local g <close> = ttail.gnuplot()
g:data("D", { 1, 2, 3, 4, 5 }, { 1, 0 / 0, 0 / 0, 4, 5 })
g:send("print $D")
local out = g:sync()
t:ok(out == "1 1\n\n4 4\n5 5\n\n", "datablock: a run of NaN rows becomes one blank line", out)
g:data("E", { 0.1, 1 / 3 })
g:send("print $E")
out = g:sync()
t:ok(out == "0.10000000000000001\n0.33333333333333331\n\n", "datablock: numbers with 17 digits", out)
local none, err = g:send("plot $NOPE"):sync()
t:ok(none == nil and err == "gnuplot: no datablock named $NOPE", "sync: nil, gnuplot's message", err)
g:send("print 6*7")
t:ok(g:sync() == "42\n", "sync: the session works after an error")
t:raises(function() g:data("D", { 1, 2 }, { 1 }) end, "column 2 has 1 values, column 1 has 2", "data: columns must match")
t:raises(function() g:data("no way", { 1 }) end, "datablock name", "data: name checked")
g:close()
t:raises(function() g:sync() end, "closed", "a closed session refuses work")

-- A program that is not gnuplot: silence times out, death is noticed.
local t0 = os.time()
t:raises(function() ttail.plot(with{ program = "/bin/cat", timeout = 0.3 }) end,
  "ttail.plot: gnuplot did not answer within 0.3 s", "timeout: a silent program does not hang ttail")
t:raises(function() ttail.plot(with{ program = "/bin/true" }) end, "ttail.plot: gnuplot exited unexpectedly",
  "a program that exits is reported")
t:ok(os.time() - t0 <= 5, "the failures were quick")
t:done()
