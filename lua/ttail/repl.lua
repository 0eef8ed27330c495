-- Policy of the interactive REPL (src/app/repl.c is the mechanism): which lines
-- are commands, the prompt, tab completion and how results are shown.
local ttail = require("ttail")
local commands = require("ttail.commands")

local R = {}

--- The closure that runs `line` as a command, or nil when the line is Lua:
--- the rule of commands.classify, the same for piped input, -e and
--- ttail.command.
function R.command(line, compiles)
  return commands.classify(line, compiles)
end

--- A hint for a line that is not valid Lua and looks like a mistyped
--- command ("flor on"), or nil.
function R.hint(line)
  local word = line:match("^%s*([%a_][%w_]*)%s+[^%s=]")
  if not word or commands.find(word) then return nil end
  local best = commands.nearest(word)
  if not best then return nil end
  return ("'%s' is not a command; did you mean %s? (help lists them)"):format(word, best)
end

--- The message the REPL shows for an error: its first line without the
--- positions inside the library (lua/ttail/...), and no traceback unless the error comes from a file of
--- the user's (a study run with `run`, a function defined in one).
function R.errmsg(msg)
  msg = commands.text(msg)
  local first = msg:match("^[^\n]*")
  local pos = first:match("^([^%s:]+):%d+: ")
  if pos and pos ~= "stdin" and not pos:match("^lua/ttail/") and not pos:match("^%[") then
    return msg
  end
  -- the typed line's own position stays (stdin:2: in a multi-line chunk)
  local typed = first:match("^stdin:%d+: ") or ""
  return typed .. commands.plain(first)
end

--- A note for a line that declares a local: each REPL line is a chunk of
--- its own, so the local is gone on the next line.
function R.note(line)
  local name = line:match("^%s*local%s+function%s+([%a_][%w_]*)") or
    line:match("^%s*local%s+([%a_][%w_]*)")
  if not name then return nil end
  return ("note: '%s' is local to this line; leave out 'local' to keep it"):format(name)
end

-- How much of a table the REPL shows: nesting depth and entries per table.
R.show_depth, R.show_items = 3, 40

local function is_plain(v)
  if rawequal(v, ttail.options) then return true end   -- a proxy shown by its values
  if type(v) ~= "table" then return false end
  local mt = getmetatable(v)
  return mt == nil or (type(mt) == "table" and rawget(mt, "__tostring") == nil
    and rawget(mt, "__name") == nil)
end

local function key_order(a, b)
  local ta, tb = type(a), type(b)
  if ta ~= tb then return ta < tb end
  if ta == "number" or ta == "string" then return a < b end
  return tostring(a) < tostring(b)
end

local function render(v, depth, seen)
  if type(v) == "string" then return ("%q"):format(v) end
  if not is_plain(v) then return tostring(v) end
  if seen[v] then return "<cycle>" end
  if depth > R.show_depth then return "{...}" end
  seen[v] = true
  local parts, n = {}, #v
  for i = 1, math.min(n, R.show_items) do parts[#parts + 1] = render(v[i], depth + 1, seen) end
  local keys = {}
  for k in pairs(v) do
    if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
  end
  table.sort(keys, key_order)
  for _, k in ipairs(keys) do
    if #parts >= R.show_items then break end
    local name = type(k) == "string" and k:match("^[%a_][%w_]*$") and k
      or "[" .. render(k, depth + 1, seen) .. "]"
    parts[#parts + 1] = name .. " = " .. render(v[k], depth + 1, seen)
  end
  seen[v] = nil
  local more = n + #keys - #parts
  if more > 0 then parts[#parts + 1] = ("... (%d more)"):format(more) end
  if #parts == 0 then return "{}" end
  return "{ " .. table.concat(parts, ", ") .. " }"
end

--- Print REPL results through the global print (nothing for no values,
--- as lua.c); plain tables (no
--- __tostring) are shown as Lua constructors, R.show_depth levels deep and
--- R.show_items entries wide, instead of "table: 0x...".
function R.print(...)
  local out = table.pack(...)
  -- nothing to show: a plot drawn on the terminal returns no values
  if out.n == 0 then return end
  for i = 1, out.n do
    if is_plain(out[i]) then out[i] = render(out[i], 1, {}) end
  end
  return print(table.unpack(out, 1, out.n))
end

--- True once the quit command ran.
function R.done()
  return commands.quit == true
end

--- The prompt for the first (level 1) or a continuation line; _PROMPT and
--- _PROMPT2 override them as in lua.c. The first shows the session the way
--- XFOIL shows its mode: the case, the method and solver, the toggles that
--- are on, and incidence and aoa when set: ttail[canonical_ttail aim pk
--- floor quadratic chordwise inc=3]> .
function R.prompt(level)
  local custom = rawget(_G, level == 1 and "_PROMPT" or "_PROMPT2")
  if custom ~= nil then return tostring(custom) end
  if level ~= 1 then return ">> " end
  local o = ttail.options
  local parts = {}
  if o.case then parts[#parts + 1] = o.case end
  -- the property scales of the model (the explorer's factors among them)
  local co, scales = o.case_options or {}, {}
  for k, v in pairs(co) do
    if tostring(k):match("_scale$") then scales[#scales + 1] = ("%s=%g"):format(k, v) end
  end
  table.sort(scales)
  for _, w in ipairs(scales) do parts[#parts + 1] = w end
  parts[#parts + 1] = o.method
  parts[#parts + 1] = commands.solver_of(o.method, o.solver)
  for _, k in ipairs({ "floor", "quadratic", "chordwise" }) do
    -- a toggle the method does not use is not shown as set
    if o[k] and commands.applies(o.method, k) then parts[#parts + 1] = k end
  end
  local inc = o.incidence
  if type(inc) == "number" and inc ~= 0 then parts[#parts + 1] = ("inc=%g"):format(inc)
  elseif type(inc) == "table" and next(inc) then parts[#parts + 1] = "inc=..." end
  if o.aoa ~= 0 then parts[#parts + 1] = ("aoa=%g"):format(o.aoa) end
  if o.junction then
    parts[#parts + 1] = commands.applies(o.method, "junction") and o.junction or o.junction .. ":n/a"
  end
  return "ttail[" .. table.concat(parts, " ") .. "]> "
end

local keywords = {
  "and", "break", "do", "else", "elseif", "end", "false", "for", "function", "goto", "if",
  "in", "local", "nil", "not", "or", "repeat", "return", "then", "true", "until", "while",
}

local function index(v, k)
  local ok, r = pcall(function() return v[k] end)
  if ok then return r end
  return nil
end

-- The fields of result classes whose __index is a C function, shown when
-- the object has them (others may add fields: r.CL_htp, r.note).
R.fields = {
  ["ttail.flutter"] = { "speed", "frequency", "k", "mode", "method", "solver", "toggles", "mesh",
    "rho", "mach", "bref", "nmodes", "nV", "nonconverged", "points", "curves", "CL", "CL_htp",
    "note", "incidence", "aoa" },
}
-- Lua method tables of classes, by metatable name.
local function lua_methods(name)
  if name == "ttail.flutter" then
    local ok, F = pcall(require, "ttail.flutter")
    return ok and F.methods or nil
  end
  return nil
end

-- Names reachable from v: its own keys when a table, then what its
-- metatable offers (an __index table, or `methods` for classes whose
-- __index is a function, such as ttail.model), the fields of a result or
-- modes object (R.fields, its user values).
local function names(v, out, depth)
  if depth > 4 then return out end
  if type(v) == "table" then
    for k in pairs(v) do
      if type(k) == "string" and k:match("^[%a_][%w_]*$") then out[k] = true end
    end
  end
  local mt = getmetatable(v)
  if type(mt) == "table" then
    local idx = rawget(mt, "__index")
    if type(idx) == "table" then names(idx, out, depth + 1) end
    local methods = rawget(mt, "methods")
    if type(methods) == "table" then names(methods, out, depth + 1) end
    local cls = rawget(mt, "__name")
    local lm = lua_methods(cls)
    if lm then names(lm, out, depth + 1) end
    for _, k in ipairs(R.fields[cls] or {}) do
      if index(v, k) ~= nil then out[k] = true end
    end
    if type(v) == "userdata" then
      for n = 1, 4 do
        local uv, ok = debug.getuservalue(v, n)
        if not ok then break end
        if type(uv) == "table" then
          for k in pairs(uv) do
            if type(k) == "string" and k:match("^[%a_][%w_]*$") then out[k] = true end
          end
        end
      end
    end
  end
  return out
end

local function suffix(v)
  local t = type(v)
  if t == "function" then return "(" end
  if t == "table" then return "." end
  return ""
end

--- Completions of `text`, the word under the cursor; `before` is the line
--- before it. Returns a sorted list of whole replacement words.
-- The words an option string may hold, by option name: inside
-- r:plot{kind=" or m:flutter{method=" these are offered.
R.option_choices = {
  method = function() return commands.names.methods end,
  solver = function() return commands.names.solvers end,
  junction = ttail.option_specs.junction.choices,
  kind = { "vg", "vf", "root" },
  term = { "dumb", "png", "svg", "window" },
  scheme = ttail.option_specs.scheme.choices,
  interp = ttail.option_specs.interp.choices,
  htp = { "lumped", "beam" },
}

-- The words the first argument of command c completes to.
local function argument_words(c)
  if c.choices then return c.choices end
  if c.name == "help" then
    local t = {}
    for i, d in ipairs(commands.list) do t[i] = d.name end
    return t
  end
  local what = c.complete
  if type(what) == "table" then return what end
  if what == "cases" then return commands.cases() or {} end
  if what == "surfaces" then
    local m = rawget(_G, "m")
    if m == nil then return {} end
    local ok, _, pivoted = pcall(commands.surfaces, m)
    return ok and pivoted or {}
  end
  if what == "params" then
    local t = { "incidence", "aoa", "mach", "rho", "altitude" }
    for k, v in pairs(ttail.options.case_options or {}) do
      if type(v) == "number" then t[#t + 1] = k end
    end
    return t
  end
  return nil
end

-- Is path a directory? (reading one fails with EISDIR)
local function is_dir(path)
  local f = io.open(path, "r")
  if not f then return false end
  local ok, _, code = f:read(0)
  f:close()
  return ok == nil and code == 21
end

--- R.files(dir, text) -> the names in directory dir ("" the current one,
--- else ending in /) that start with text, directories with a / after.
function R.files(dir, text)
  local out = {}
  for _, f in ipairs(ttail.listdir(dir == "" and "." or dir)) do
    if f:sub(1, #text) == text then out[#out + 1] = is_dir(dir .. f) and f .. "/" or f end
  end
  table.sort(out)
  return out
end

local function sorted_unique(out)
  table.sort(out)
  local uniq = {}
  for _, s in ipairs(out) do if uniq[#uniq] ~= s then uniq[#uniq + 1] = s end end
  return uniq
end

--- Completions of `text`, the word under the cursor; `before` is the line
--- before it. Returns a sorted list of whole replacement words: command
--- arguments, the choices of an option string (kind=", method="), fields
--- and methods after . and : (names starting with _ only when typed).
function R.complete(text, before)
  before = before or ""
  local out = {}
  local function add(s)
    out[#out + 1] = s
  end
  local function starts(s, p) return s:sub(1, #p) == p end
  local first = before:match("^%s*$") ~= nil

  -- A command's arguments: a word followed by a blank is the command
  -- even when it is a Lua global too (load, ttail(1) THE REPL).
  local cmdword, args = before:match("^%s*([%a_][%w_]*)%s+(.-)$")
  local c = cmdword and commands.find(cmdword)
  if c then
    -- the word break characters include '/': the path typed so far is
    -- the tail of `before` (out/) and text is its last part (r.f0)
    local dirpart = args:match("(%S*)$")
    local argn = select(2, args:sub(1, #args - #dirpart):gsub("%S+", "")) + 1
    local path_like = dirpart ~= "" or text:find("[./]")
    if c.files and (argn == c.files or (c.files == 2 and argn == 1 and path_like)) then
      for _, f in ipairs(R.files(dirpart, text)) do add(f) end
      if argn == 1 and c.files == 2 then
        for _, w in ipairs(argument_words(c) or {}) do if starts(w, text) then add(w) end end
      end
      return sorted_unique(out)
    end
    local words = argn == 1 and dirpart == "" and argument_words(c)
    if words then
      for _, w in ipairs(words) do if starts(w, text) then add(w) end end
      return sorted_unique(out)
    end
  end

  local key = before:match("([%a_][%w_]*)%s*=%s*[\"']$")
  if key and R.option_choices[key] then
    local words = R.option_choices[key]
    if type(words) == "function" then words = words() end
    for _, w in ipairs(words) do if starts(w, text) then add(w) end end
    return sorted_unique(out)
  end

  local path, sep, last = text:match("^([%a_][%w_%.:]-)([%.:])([%w_]*)$")
  if path then
    local v = _G
    for seg in path:gmatch("[^%.:]+") do
      v = index(v, seg)
      if v == nil then return out end
    end
    for k in pairs(names(v, {}, 0)) do
      if starts(k, last) and (k:sub(1, 1) ~= "_" or last:sub(1, 1) == "_") then
        local val = index(v, k)
        if sep == "." or type(val) == "function" then add(path .. sep .. k .. suffix(val)) end
      end
    end
  elseif text:match("^[%a_]?[%w_]*$") then
    for k in pairs(names(_G, {}, 0)) do
      if starts(k, text) then add(k .. suffix(rawget(_G, k))) end
    end
    for _, k in ipairs(keywords) do if starts(k, text) then add(k) end end
    if first then
      for _, d in ipairs(commands.list) do
        if starts(d.name, text) and rawget(_G, d.name) == nil then add(d.name) end
      end
    end
  end
  table.sort(out)
  -- one entry per word: a command and a keyword may coincide
  local uniq = {}
  for _, s in ipairs(out) do if uniq[#uniq] ~= s then uniq[#uniq + 1] = s end end
  return uniq
end

return R
