-- ttail.plot{...}: line plots through a gnuplot session (ttail.gnuplot, the
-- mechanism in src/lua/l_plot.c). The policy lives here: strict options, the
-- choice of terminal and the gnuplot script.
--
--   ttail.plot{ title=, xlabel=, ylabel=, y2label=, zlabel=,
--               series = { { x=, y=, [z=], title=, with="lines"|"points"|"linespoints",
--                            color=, width=, marker=true, axis="y2" }, ... },   -- z in every series: splot
--               hlines = { y, ... }, labels = { { x=, y=, [z=], text= }, ... },
--               xrange = {a, b}, yrange =, zrange =,     -- nil ends autoscale
--               commands = { "raw gnuplot line", ... },  -- sent before the plot
--               dumb_commands = { ... },  -- instead of commands for text
--               term = "dumb"|"png"|"svg"|"window", output = PATH, size = {w, h},
--               key = true|false|"gnuplot key spec", enhanced = false,
--               print = true, program = PATH, timeout = seconds }
--
-- Terminal: term wins; else output's extension (.png, .svg, .txt); else a
-- window when a display is there and stdout is a terminal; else dumb text.
-- A window without a display, or from a gnuplot built without windows,
-- falls back to dumb text.
-- The key goes outside the plot, right, unless key says otherwise, so it
-- never covers the data. A marker series is points that stand out: X in
-- text, large black discs in pictures; hlines are dotted in text, so they
-- never share a character with a curve.
-- Returns the output path for a file, the text for dumb with print =
-- false, and nothing when the plot was printed or went to a window (the
-- REPL then has nothing to echo). A gnuplot error raises
-- "ttail.plot: gnuplot: MESSAGE". x defaults to 1..#y; NaN entries (0/0)
-- in x, y or z break the curve.
local M = {}

local Bad = {}

local function bad(fmt, ...)
  error(setmetatable({ msg = fmt:format(...) }, Bad), 0)
end

local known = {
  title = "string", xlabel = "string", ylabel = "string", y2label = "string", zlabel = "string",
  series = "table", hlines = "table", labels = "table",
  xrange = "table", yrange = "table", zrange = "table", commands = "table", dumb_commands = "table",
  term = "string", output = "string", size = "table", key = true, enhanced = "boolean",
  print = "boolean", program = "string", timeout = "number",
}
local series_keys = { x = "table", y = "table", z = "table", title = "string", with = "string",
  color = "string", width = "number", marker = "boolean", axis = "string" }
local label_keys = { x = "number", y = "number", z = "number", text = "string" }
local styles = { lines = true, points = true, linespoints = true }
local terms = { dumb = true, png = true, svg = true, window = true }
local by_extension = { png = "png", svg = "svg", txt = "dumb" }

-- "; did you mean 'KEY'?" for a key within two edits of a known one.
local function near(k, keys)
  if type(k) ~= "string" then return "" end
  local names = {}
  for n in pairs(keys) do names[#names + 1] = n end
  local best = require("ttail.util").nearest(k, names)
  return best and ("; did you mean '%s'?"):format(best) or ""
end

local function strict(t, keys, what)
  for k, v in next, t do
    local want = type(k) == "string" and keys[k]
    if not want then bad("%sunknown option '%s'%s", what, tostring(k), near(k, keys)) end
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
-- Double-quoted, for titles: a newline in the text starts a second line.
local function dquote(s)
  return '"' .. (tostring(s):gsub('[\\"]', "\\%0"):gsub("\n", "\\n")) .. '"'
end

-- Lines longer than width broken after ", " or "; " (else at a blank), so
-- a long title is not clipped at the edges of the picture.
local function wrap(text, width)
  local out = {}
  for line in (text .. "\n"):gmatch("([^\n]*)\n") do
    while #line > width do
      local cut
      for i = width, 2, -1 do
        local c = line:sub(i, i)
        if (c == "," or c == ";") and line:sub(i + 1, i + 1) == " " then cut = i break end
      end
      if not cut then cut = line:sub(1, width):match(".*() ") end
      if not cut or cut < 2 then break end
      out[#out + 1] = line:sub(1, cut)
      line = line:sub(cut + 1):gsub("^ +", "")
    end
    out[#out + 1] = line
  end
  return table.concat(out, "\n")
end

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
  if o.dumb_commands then list(o.dumb_commands, "option 'dumb_commands'", "string") end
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
    if s.axis and s.axis ~= "y1" and s.axis ~= "y2" then
      bad("%soption 'axis' must be y1 or y2 (got '%s')", what, s.axis)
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
  if o.output and o.output:find("\0", 1, true) then bad("option 'output' must not contain a NUL byte") end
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

-- Batch 1: the terminal. Returns the terminal as it turned out (a window
-- may fall back to text) and the width of the title in characters (nil for
-- a window, whose size is not known).
local function set_terminal(g, o, term, console)
  local enh = o.enhanced and "enhanced" or "noenhanced"
  local width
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
    width = w - 2
  elseif term == "png" or term == "svg" then
    local w, h = 640, 480
    if o.size then w, h = o.size[1], o.size[2] end
    g:send(("set term %s size %d,%d %s"):format(term == "png" and "pngcairo" or "svg", w, h, enh))
    width = w // 9      -- characters of the default 12 pt font
  end
  return term, width
end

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

  -- Batch 1: the terminal, so a bad output path is reported as such.
  local width
  term, width = set_terminal(g, o, term, console)
  sync(g)
  if o.output then
    g:send("set output " .. quote(o.output))
    local ok, e = g:sync()
    if not ok then bad("gnuplot: cannot open output '%s': %s", o.output, (e:gsub("^gnuplot: ", ""))) end
  end

  -- Batch 2: decorations, data, the user's own commands.
  -- a series on the right-hand axis: that axis gets its own tics
  for _, sr in ipairs(o.series) do
    if sr.axis == "y2" then g:send("set y2tics; set ytics nomirror") break end
  end
  for _, k in ipairs({ "title", "xlabel", "ylabel", "y2label", "zlabel" }) do
    local text = o[k]
    if text and k == "title" and width then text = wrap(text, width) end
    if text then g:send(("set %s %s"):format(k, dquote(text))) end
  end
  for _, r in ipairs({ "xrange", "yrange", "zrange" }) do
    local v = o[r]
    if v then
      g:send(("set %s [%s:%s]"):format(r, v[1] and fmt(v[1]) or "*", v[2] and fmt(v[2]) or "*"))
    end
  end
  if o.key == false then g:send("unset key")
  elseif type(o.key) == "string" then g:send("set key " .. o.key)
  elseif three then g:send("set key outside right top vertical")
  else g:send("set key below horizontal center width 2") end
  for i, l in ipairs(o.labels or {}) do
    local at = three and ("%s,%s,%s"):format(fmt(l.x), fmt(l.y), fmt(l.z or 0))
      or ("%s,%s"):format(fmt(l.x), fmt(l.y))
    g:send(("set label %d %s at %s point pointtype 7 offset character 1,0.5"):format(i, quote(l.text), at))
  end
  -- The reference lines: first in text, where curves are drawn over the
  -- dots; last in pictures, a dashed black line over the curves, so a
  -- curve that runs along it (a mode at g = 0) cannot hide it.
  local clauses, after = {}, {}
  for _, y in ipairs(o.hlines or {}) do
    if term == "dumb" then clauses[#clauses + 1] = fmt(y) .. " with points pointtype '.' notitle"
    else after[#after + 1] = fmt(y) .. " with lines linecolor rgb 'black' dashtype 2 linewidth 1.5 notitle" end
  end
  for i, s in ipairs(o.series) do
    local x = s.x
    if not x then
      x = {}
      for j = 1, #s.y do x[j] = j end
    end
    local name = "TT" .. i
    if three then g:data(name, x, s.y, s.z) else g:data(name, x, s.y) end
    local c = ("$%s using %s with %s"):format(name, three and "1:2:3" or "1:2", s.with or (s.marker and "points" or "lines"))
    -- Series i keeps line type i (its character in text) whatever is drawn before it.
    c = c .. " linetype " .. i
    if s.marker then
      c = c .. (term == "dumb" and " pointtype 'X'" or " pointtype 7 pointsize 2")
      if not s.color then c = c .. " linecolor rgb 'black'" end
    end
    if s.color then c = c .. " linecolor rgb " .. quote(s.color) end
    if s.width then c = c .. (" linewidth %s"):format(fmt(s.width)) end
    if s.axis == "y2" then c = c .. " axes x1y2" end
    c = c .. (s.title and " title " .. quote(s.title) or " notitle")
    clauses[#clauses + 1] = c
  end
  for _, c in ipairs(after) do clauses[#clauses + 1] = c end
  if o.hlines and term == "dumb" then g:send("set samples 400") end
  for _, c in ipairs((term == "dumb" and o.dumb_commands) or o.commands or {}) do g:send(c) end
  sync(g)

  -- Batch 3: the plot; closing the output finishes the file.
  g:send((three and "splot " or "plot ") .. table.concat(clauses, ", "))
  if o.output then g:send("unset output") end
  local text = sync(g)
  if o.output then return o.output end
  if term == "window" then return end
  -- Drop the form feed, the blank top margin and trailing blanks.
  text = text:gsub("^\f", ""):gsub("^[ \n]*\n", ""):gsub(" +\n", "\n"):gsub("%s+$", "")
  if o.print == false then return text end
  io.write(text, "\n")
end

function M.plot(opts)
  local r = table.pack(pcall(run, opts))
  -- a plot shown on the terminal returns no values, so the REPL echoes nothing
  if r[1] then return table.unpack(r, 2, r.n) end
  local res = r[2]
  if getmetatable(res) == Bad then error("ttail.plot: " .. res.msg, 2) end
  error(res, 0)
end

-- ---- flutter results: r:plot ----

local function finite(x) return x == x and x ~= math.huge and x ~= -math.huge end

-- The conditions worth a title from r.toggles ("floor=off scheme=parabolic
-- aoa=0 htp=3deg quadratic=on ..."): the floor, the angles and the
-- switches a user turns; the scheme, the term list and cv stay in r.toggles.
local TITLE_KEYS = { floor = true, aoa = true, quadratic = true, chordwise = true, junction = true,
  damping = true }

local function conditions(r)
  local out = {}
  for tok in r.toggles:gmatch("%S+") do
    local k, v = tok:match("^([%w_]+)=([^%s:()]+)$")
    if k and (TITLE_KEYS[k] or v:match("deg$")) then
      if k == "aoa" then v = v .. "deg" end
      if require("ttail").toggle_changes(r.method, k) then
        out[#out + 1] = k .. " " .. v:gsub("deg$", " deg")
      end
    end
  end
  return table.concat(out, ", ")
end

--- The title of a result's plot: "CASE: METHOD SOLVER, KIND; conditions"
--- (the case the session loaded unless name is given)
--- and a second line with the density, Mach number and mesh.
local KIND_NAMES = { vg = "V-g", vf = "V-f", root = "root locus" }

function M.result_title(r, kind, name)
  name = name or r:provenance().case
  local lines = { ("%s%s, %s %s: %s"):format(name and (name .. ": ") or "", KIND_NAMES[kind] or kind,
    r.method, r.solver, r.speed and ("flutter %.4g m/s, %.3g Hz, mode %d"):format(r.speed, r.frequency, r.mode)
      or "no flutter in the range") }
  local cond = conditions(r)
  if cond ~= "" then lines[#lines + 1] = cond end
  lines[#lines + 1] = ("rho %.4g kg/m3, Mach %.3g; %s"):format(r.rho, r.mach, r.mesh)
  return table.concat(lines, "\n")
end

-- The modes that matter: the damping crosses g = 0 or comes within margin
-- of it, or the frequency comes within a factor fratio of the flutter
-- frequency (the modes the flutter mode couples with).
local function near_modes(r, margin, fratio)
  local list = {}
  local ff = r.speed and r.frequency
  for m, c in ipairs(r.curves) do
    local top, close = -math.huge, false
    for i = 1, r.nV do
      if finite(c.g[i]) then top = math.max(top, c.g[i]) end
      local f = c.f[i]
      if ff and finite(f) and f > 0 and f <= ff * fratio and f >= ff / fratio then close = true end
    end
    if top >= -margin or close then list[#list + 1] = m end
  end
  if #list == 0 then
    for m = 1, #r.curves do list[m] = m end
  end
  return list
end

local result_opts = { kind = "string", term = "string", output = "string", size = "table",
  title = "string", print = "boolean", xrange = "table", yrange = "table", modes = true,
  margin = "number", fratio = "number", name = "string" }

-- The damping beyond which a V-g plot clips its axis (|g|).
local G_CLIP = 0.4

local AXES = {
  vg = { "V [m/s] (true airspeed)", "damping g", function(c, i) return c.V[i], c.g[i] end },
  vf = { "V [m/s] (true airspeed)", "frequency [Hz]", function(c, i) return c.V[i], c.f[i] end },
  root = { "Re p [rad/s]", "Im p [rad/s]", function(c, i) return c.re[i], c.im[i] end },
}

local function result_check(opts)
  if type(opts) ~= "table" then error(("r:plot: options must be a table (got %s)"):format(type(opts)), 0) end
  for k, v in next, opts do
    local want = type(k) == "string" and result_opts[k]
    if not want then error(("r:plot: unknown option '%s'%s"):format(tostring(k), near(k, result_opts)), 0) end
    if want ~= true and type(v) ~= want then
      error(("r:plot: option '%s' must be a %s (got %s)"):format(k, want, type(v)), 0)
    end
  end
  local kind = opts.kind or "vg"
  if not AXES[kind] then error(("r:plot: kind must be \"vg\", \"vf\" or \"root\" (got %q)"):format(kind), 0) end
  if opts.margin and not (opts.margin >= 0 and opts.margin < math.huge) then
    error("r:plot: option 'margin' must be a non-negative number", 0)
  end
  if opts.fratio and not (opts.fratio >= 1 and opts.fratio < math.huge) then
    error("r:plot: option 'fratio' must be a number of at least 1", 0)
  end
  local modes = opts.modes
  if modes ~= nil and modes ~= "all" and modes ~= "near" and type(modes) ~= "table" then
    error("r:plot: option 'modes' must be \"all\", \"near\" or a list of mode numbers", 0)
  end
  return kind
end

local function chosen_modes(r, kind, opts)
  local modes = opts.modes or (kind == "vf" and "near" or "all")
  if modes == "near" then return near_modes(r, opts.margin or 0.05, opts.fratio or 2) end
  local list = {}
  if modes == "all" then
    for m = 1, #r.curves do list[m] = m end
    return list
  end
  for i, m in ipairs(modes) do
    if math.type(m) ~= "integer" or m < 1 or m > #r.curves then
      error(("r:plot: option 'modes': entry %d must be a mode number 1..%d"):format(i, #r.curves), 0)
    end
    list[i] = m
  end
  return list
end

--- r:plot{...} (ttail-lua(3)): the result's curves through M.plot, the
--- key outside the plot, the flutter point a marker named in the key.
--- Called from the result's method as a tail call, so errors at level 2
--- point at the caller of r:plot.
function M.result(r, opts)
  opts = plain(opts or {})
  local ok, kind = pcall(result_check, opts)
  if not ok then error(kind, 2) end
  local ok2, modes = pcall(chosen_modes, r, kind, opts)
  if not ok2 then error(modes, 2) end
  local ax = AXES[kind]
  local series = {}
  local with = require("ttail").solver_sweeps_k(r.solver) and "lines" or "linespoints"
  local flo, fhi = math.huge, 0
  for _, m in ipairs(modes) do
    local c = r.curves[m]
    local x, y = {}, {}
    for i = 1, r.nV do
      local a, b = ax[3](c, i)
      if finite(a) and finite(b) then x[#x + 1], y[#y + 1] = a, b end
      if finite(c.f[i]) and c.f[i] > 0 then flo, fhi = math.min(flo, c.f[i]), math.max(fhi, c.f[i]) end
    end
    series[#series + 1] = { x = x, y = y, title = "mode " .. m, with = with }
  end
  if r.speed then
    local px, py
    if kind == "vg" then px, py = r.speed, 0
    elseif kind == "vf" then px, py = r.speed, r.frequency
    else px, py = 0, 2 * math.pi * r.frequency end
    series[#series + 1] = { x = { px }, y = { py }, marker = true,
      title = "flutter" }
  end
  -- Frequencies a decade apart or more: a log axis keeps the low modes apart.
  local logf = kind == "vf" and fhi > 10 * flo
  -- V-g: strongly damped modes would squash the crossing to a line at the
  -- top; the damping axis stops at G_CLIP unless yrange says otherwise.
  local yrange, ylabel = opts.yrange, logf and (ax[2] .. ", log scale") or ax[2]
  if kind == "vg" and not yrange then
    local glo, ghi = 0, 0
    for _, sr in ipairs(series) do
      if not sr.marker then
        for _, g in ipairs(sr.y) do glo, ghi = math.min(glo, g), math.max(ghi, g) end
      end
    end
    if glo < -G_CLIP or ghi > G_CLIP then
      yrange = { math.max(glo, -G_CLIP), math.min(ghi, G_CLIP) }
      if yrange[2] - yrange[1] < 0.02 then yrange[2] = yrange[1] + 0.02 end
      ylabel = ("damping g (axis clipped to [%g, %g])"):format(-G_CLIP, G_CLIP)
    end
  end
  local p = {
    title = opts.title or M.result_title(r, kind, opts.name),
    xlabel = ax[1], ylabel = ylabel, series = series,
    hlines = kind == "vg" and { 0 } or nil,
    term = opts.term, output = opts.output, size = opts.size, print = opts.print,
    xrange = opts.xrange, yrange = yrange,
    -- A margin inside the axes, so no curve or marker runs along the border.
    commands = { "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05" },
  }
  if kind ~= "root" then table.insert(p.commands, "set autoscale xfix") end
  if logf then table.insert(p.commands, "set logscale y; set autoscale yfix") end
  -- The root locus's stability boundary is the imaginary axis.
  if kind == "root" then
    table.insert(p.commands, "set arrow from 0, graph 0 to 0, graph 1 nohead dashtype 2 linecolor rgb 'black' back")
  end
  local ok3, res = pcall(M.plot, p)
  if not ok3 then
    error((tostring(res):gsub("^[^\n]-:%d+: ", ""):gsub("^ttail%.plot: ", "r:plot: ")), 2)
  end
  return res
end

return M
