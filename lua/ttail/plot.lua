-- ttail.plot{...}: line plots through a gnuplot session (ttail.gnuplot, the
-- mechanism in src/lua/l_plot.c). The policy lives here: strict options, the
-- choice of terminal and the gnuplot script.
--
--   ttail.plot{ title=, xlabel=, ylabel=, zlabel=,
--               series = { { x=, y=, [z=], title=, with="lines"|"points"|"linespoints",
--                            color=, width= }, ... },   -- z in every series: splot
--               hlines = { y, ... }, labels = { { x=, y=, [z=], text= }, ... },
--               xrange = {a, b}, yrange =, zrange =,     -- nil ends autoscale
--               commands = { "raw gnuplot line", ... },  -- sent before the plot
--               term = "dumb"|"png"|"svg"|"window", output = PATH, size = {w, h},
--               key = true|false|"gnuplot key spec", enhanced = false,
--               print = true, program = PATH, timeout = seconds }
--
-- Terminal: term wins; else output's extension (.png, .svg, .txt); else a
-- window when a display is there and stdout is a terminal; else dumb text.
-- A window without a display, or from a gnuplot built without windows,
-- falls back to dumb text.
-- Returns the output path for a file, the text for dumb (printed unless
-- print = false), true for a window. A gnuplot error raises
-- "ttail.plot: gnuplot: MESSAGE". x defaults to 1..#y; NaN entries (0/0)
-- in x, y or z break the curve.
local M = {}

local Bad = {}

local function bad(fmt, ...)
  error(setmetatable({ msg = fmt:format(...) }, Bad), 0)
end

local known = {
  title = "string", xlabel = "string", ylabel = "string", zlabel = "string",
  series = "table", hlines = "table", labels = "table",
  xrange = "table", yrange = "table", zrange = "table", commands = "table",
  term = "string", output = "string", size = "table", key = true, enhanced = "boolean",
  print = "boolean", program = "string", timeout = "number",
}
local series_keys = { x = "table", y = "table", z = "table", title = "string", with = "string",
  color = "string", width = "number" }
local label_keys = { x = "number", y = "number", z = "number", text = "string" }
local styles = { lines = true, points = true, linespoints = true }
local terms = { dumb = true, png = true, svg = true, window = true }
local by_extension = { png = "png", svg = "svg", txt = "dumb" }

local function strict(t, keys, what)
  for k, v in next, t do
    local want = type(k) == "string" and keys[k]
    if not want then bad("%sunknown option '%s'", what, tostring(k)) end
    if want ~= true and type(v) ~= want then
      bad("%soption '%s' must be a %s (got %s)", what, k, want, type(v))
    end
  end
end

local function list(t, what, kind)
  if type(t) ~= "table" then bad("%s must be a list (got %s)", what, type(t)) end
  local n = rawlen(t)
  for k in next, t do
    if math.type(k) ~= "integer" or k < 1 or k > n then bad("%s must be a list", what) end
  end
  if kind then
    for i = 1, n do
      if type(rawget(t, i)) ~= kind then bad("%s[%d] must be a %s", what, i, kind) end
    end
  end
  return n
end

local function numbers(t, what)
  local n = list(t, what)
  for i = 1, n do
    if type(t[i]) ~= "number" then bad("%s[%d] is not a number", what, i) end
  end
  return n
end

local function range(r, what)
  for k in pairs(r) do
    if k ~= 1 and k ~= 2 then bad("option '%s' must be {a, b}", what) end
  end
  for i = 1, 2 do
    if r[i] ~= nil and type(r[i]) ~= "number" then bad("option '%s' must be {a, b}", what) end
  end
end

local function fmt(v) return ("%.17g"):format(v) end

-- gnuplot single-quoted string: no escapes inside, '' stands for '.
local function quote(s) return "'" .. (tostring(s):gsub("'", "''")) .. "'" end

local function check(o)
  if type(o) ~= "table" then bad("options must be a table (got %s)", type(o)) end
  strict(o, known, "")
  if o.key ~= nil and type(o.key) ~= "boolean" and type(o.key) ~= "string" then
    bad("option 'key' must be true, false or a string")
  end
  if o.term and not terms[o.term] then bad("option 'term' must be dumb, png, svg or window (got '%s')", o.term) end
  if o.size then
    if list(o.size, "option 'size'") ~= 2 or math.type(o.size[1]) ~= "integer" or
        math.type(o.size[2]) ~= "integer" or o.size[1] < 1 or o.size[2] < 1 then
      bad("option 'size' must be {width, height} in positive integers")
    end
  end
  if o.timeout and not (o.timeout > 0 and o.timeout < math.huge) then
    bad("option 'timeout' must be positive and finite")
  end
  for _, r in ipairs({ "xrange", "yrange", "zrange" }) do
    if o[r] then range(o[r], r) end
  end
  if o.commands then list(o.commands, "option 'commands'", "string") end
  if o.hlines then numbers(o.hlines, "option 'hlines'") end
  if o.labels then
    list(o.labels, "option 'labels'", "table")
    for i, l in ipairs(o.labels) do
      strict(l, label_keys, ("label %d: "):format(i))
      if not (l.x and l.y and l.text) then bad("label %d needs x, y and text", i) end
    end
  end
  if not o.series or list(o.series, "option 'series'", "table") == 0 then
    bad("option 'series' must be a non-empty list of series")
  end
  local three
  for i, s in ipairs(o.series) do
    local what = ("series %d: "):format(i)
    strict(s, series_keys, what)
    if s.with and not styles[s.with] then
      bad("%soption 'with' must be lines, points or linespoints (got '%s')", what, s.with)
    end
    if not s.y then bad("%sy is required", what) end
    local n = numbers(s.y, ("series %d y"):format(i))
    if s.x then
      local nx = numbers(s.x, ("series %d x"):format(i))
      if nx ~= n then bad("series %d: x has %d values, y has %d", i, nx, n) end
    end
    if s.z then
      local nz = numbers(s.z, ("series %d z"):format(i))
      if nz ~= n then bad("series %d: z has %d values, y has %d", i, nz, n) end
    end
    if three == nil then three = s.z ~= nil
    elseif three ~= (s.z ~= nil) then bad("series %d: either every series has z (3-D) or none", i) end
  end
  if three and o.hlines then bad("option 'hlines' needs a 2-D plot") end
  if o.term == "window" and o.output then bad("term 'window' writes no file: drop option 'output'") end
  local term = o.term
  if not term and o.output then
    local ext = o.output:match("%.(%w+)$")
    term = ext and by_extension[ext:lower()]
    if not term then bad("option 'output': cannot tell the terminal from '%s'; give term=", o.output) end
  end
  if (term == "png" or term == "svg") and not o.output then
    bad("term '%s' needs option 'output'", term)
  end
  return three, term
end

-- Sync and turn a gnuplot error into ours; warnings go to stderr.
local function sync(g)
  local out, err = g:sync()
  if not out then bad("%s", err) end
  local w = g:errors()
  if w:find("%S") then
    for line in w:gmatch("[^\n]+") do
      if line:find("%S") then io.stderr:write("ttail.plot: gnuplot: ", (line:gsub("^%s+", "")), "\n") end
    end
  end
  return out
end

-- The options as plain tables: no metamethod of the caller's runs while
-- they are checked and used.
local plain = require("ttail.util").plain

local function run(o)
  if type(o) ~= "table" then bad("options must be a table (got %s)", type(o)) end
  o = plain(o)
  local three, term = check(o)
  local ttail = require("ttail")
  local g0, err = ttail.gnuplot{ program = o.program, timeout = o.timeout }
  if not g0 then bad("%s", err) end
  local g <close> = g0
  local console = g:console()
  -- Neither term nor output: a window for people at a display, else text.
  term = term or ((console.display and console.tty) and "window" or "dumb")
  if term == "window" and not console.display then term = "dumb" end   -- e.g. over ssh
  local enh = o.enhanced and "enhanced" or "noenhanced"

  -- Batch 1: the terminal, so a bad output path is reported as such.
  if term == "window" then
    g:send("print GPVAL_TERMINALS")
    local list_ = " " .. sync(g) .. " "
    local found
    for _, t in ipairs({ "qt", "wxt", "x11" }) do
      if list_:find(" " .. t .. " ", 1, true) then found = t break end
    end
    if found then
      local size = o.size and (" size %d,%d"):format(o.size[1], o.size[2]) or ""
      g:send(("set term %s persist %s%s title 'ttail'"):format(found, enh, size))
    else
      term = "dumb"   -- a gnuplot without windows: text it is
    end
  end
  if term == "dumb" then
    local w, h = 79, 24
    if o.size then w, h = o.size[1], o.size[2]
    elseif console.cols then w, h = math.max(console.cols - 1, 20), math.max(console.lines - 1, 10) end
    g:send(("set term dumb size %d,%d"):format(w, h))
  elseif term == "png" or term == "svg" then
    local w, h = 640, 480
    if o.size then w, h = o.size[1], o.size[2] end
    g:send(("set term %s size %d,%d %s"):format(term == "png" and "pngcairo" or "svg", w, h, enh))
  end
  sync(g)
  if o.output then
    g:send("set output " .. quote(o.output))
    local ok, e = g:sync()
    if not ok then bad("gnuplot: cannot open output '%s': %s", o.output, (e:gsub("^gnuplot: ", ""))) end
  end

  -- Batch 2: decorations, data, the user's own commands.
  for _, k in ipairs({ "title", "xlabel", "ylabel", "zlabel" }) do
    if o[k] then g:send(("set %s %s"):format(k, quote(o[k]))) end
  end
  for _, r in ipairs({ "xrange", "yrange", "zrange" }) do
    local v = o[r]
    if v then
      g:send(("set %s [%s:%s]"):format(r, v[1] and fmt(v[1]) or "*", v[2] and fmt(v[2]) or "*"))
    end
  end
  if o.key == false then g:send("unset key")
  elseif type(o.key) == "string" then g:send("set key " .. o.key) end
  for i, l in ipairs(o.labels or {}) do
    local at = three and ("%s,%s,%s"):format(fmt(l.x), fmt(l.y), fmt(l.z or 0))
      or ("%s,%s"):format(fmt(l.x), fmt(l.y))
    g:send(("set label %d %s at %s point pointtype 7 offset character 1,0.5"):format(i, quote(l.text), at))
  end
  local clauses = {}
  for i, s in ipairs(o.series) do
    local x = s.x
    if not x then
      x = {}
      for j = 1, #s.y do x[j] = j end
    end
    local name = "TT" .. i
    if three then g:data(name, x, s.y, s.z) else g:data(name, x, s.y) end
    local c = ("$%s using %s with %s"):format(name, three and "1:2:3" or "1:2", s.with or "lines")
    if s.color then c = c .. " linecolor rgb " .. quote(s.color) end
    if s.width then c = c .. (" linewidth %s"):format(fmt(s.width)) end
    c = c .. (s.title and " title " .. quote(s.title) or " notitle")
    clauses[#clauses + 1] = c
  end
  for _, y in ipairs(o.hlines or {}) do
    clauses[#clauses + 1] = fmt(y) .. " with lines linecolor rgb 'black' dashtype 2 notitle"
  end
  for _, c in ipairs(o.commands or {}) do g:send(c) end
  sync(g)

  -- Batch 3: the plot; closing the output finishes the file.
  g:send((three and "splot " or "plot ") .. table.concat(clauses, ", "))
  if o.output then g:send("unset output") end
  local text = sync(g)
  if o.output then return o.output end
  if term == "window" then return true end
  -- Drop the form feed, the blank top margin and trailing blanks.
  text = text:gsub("^\f", ""):gsub("^[ \n]*\n", ""):gsub(" +\n", "\n"):gsub("%s+$", "")
  if o.print ~= false then io.write(text, "\n") end
  return text
end

function M.plot(opts)
  local ok, res = pcall(run, opts)
  if ok then return res end
  if getmetatable(res) == Bad then error("ttail.plot: " .. res.msg, 2) end
  error(res, 0)
end

return M
