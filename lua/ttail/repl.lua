-- Policy of the interactive REPL (src/app/repl.c is the mechanism): which lines
-- are commands, the prompt, tab completion and how results are shown.
local ttail = require("ttail")
local commands = require("ttail.commands")

local R = {}

--- The closure that runs `line` as a command, or nil when the line is Lua.
--- A line whose first word names a command is that command, even when it
--- is also valid Lua (`case "demo"` is a call, `ca /etc/passwd` a
--- division), except where the word is used as a Lua variable: followed by
--- = . : ( [ { or a comma (`floor = 1`, `help(x)`), or alone while a global
--- of that name exists (so `help` is the command, but `m` after `m = ...`
--- is the model).
function R.command(line, compiles)
  local word, rest = line:match("^%s*([%a_][%w_]*)%s*(.-)%s*$")
  if not word and line:match("^%s*%?") then      -- XFOIL's "?" for help
    word, rest = "help", line:match("^%s*%?%s*(.-)%s*$")
  end
  local c = word and commands.find(word)
  if not c then return nil end
  if rest:match("^[=%.:%(%[{,]") and not rest:match("^==") then return nil end
  if compiles and rest == "" and rawget(_G, word) ~= nil then return nil end
  return function() return commands.run(c, rest) end
end

-- Edit distance, for suggesting a command close to a mistyped word.
local function distance(a, b)
  local prev = {}
  for j = 0, #b do prev[j] = j end
  for i = 1, #a do
    local cur = { [0] = i }
    for j = 1, #b do
      local cost = a:sub(i, i) == b:sub(j, j) and 0 or 1
      cur[j] = math.min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
    end
    prev = cur
  end
  return prev[#b]
end

--- A hint for a line that is not valid Lua and looks like a mistyped
--- command ("flor on"), or nil.
function R.hint(line)
  local word = line:match("^%s*([%a_][%w_]*)%s+[^%s=]")
  if not word or commands.find(word) then return nil end
  local best, bd
  for _, c in ipairs(commands.list) do
    local d = distance(word:lower(), c.name)
    if d <= 2 and d < #c.name and (not bd or d < bd) then best, bd = c.name, d end
  end
  if not best then return nil end
  return ("'%s' is not a command; did you mean %s? (help lists them)"):format(word, best)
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

--- Print REPL results through the global print; plain tables (no
--- __tostring) are shown as Lua constructors, R.show_depth levels deep and
--- R.show_items entries wide, instead of "table: 0x...".
function R.print(...)
  local out = table.pack(...)
  for i = 1, out.n do
    if is_plain(out[i]) then out[i] = render(out[i], 1, {}) end
  end
  return print(table.unpack(out, 1, out.n))
end

--- True once the quit command ran.
function R.done()
  return commands.quit == true
end

-- Session values that differ from the defaults appear in the prompt, the
-- way XFOIL shows its mode: quiet until something changed.
local defaults = {}
for k, v in pairs(ttail.options) do defaults[k] = v end

--- The prompt for the first (level 1) or a continuation line; _PROMPT and
--- _PROMPT2 override them as in lua.c.
function R.prompt(level)
  local custom = rawget(_G, level == 1 and "_PROMPT" or "_PROMPT2")
  if custom ~= nil then return tostring(custom) end
  if level ~= 1 then return ">> " end
  local changed = {}
  for _, c in ipairs(commands.list) do
    local k = c.option
    if k and ttail.options[k] ~= defaults[k] then
      local v = ttail.options[k]
      if type(v) == "boolean" then v = (v and "" or "no") .. k end
      changed[#changed + 1] = tostring(v)
    end
  end
  if #changed == 0 then return "ttail> " end
  return "ttail(" .. table.concat(changed, " ") .. ")> "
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

-- Names reachable from v: its own keys when a table, then what its
-- metatable offers (an __index table, or `methods` for classes whose
-- __index is a function, such as ttail.model).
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
  end
  return out
end

local function suffix(v)
  local t = type(v)
  if t == "function" then return "(" end
  if t == "table" then return "." end
  return ""
end

--- R.listdir(DIR) -> names, set by the program (src/app/repl.c), lists the
--- case directories for `case <Tab>`.

--- Completions of `text`, the word under the cursor; `before` is the line
--- before it. Returns a sorted list of whole replacement words.
function R.complete(text, before)
  before = before or ""
  local out = {}
  local function add(s)
    out[#out + 1] = s
  end
  local function starts(s, p) return s:sub(1, #p) == p end
  local first = before:match("^%s*$") ~= nil

  local cmdword = before:match("^%s*([%a_][%w_]*)%s+$")
  local c = cmdword and commands.find(cmdword)
  if c and rawget(_G, cmdword) == nil then
    if c.choices then
      for _, w in ipairs(c.choices) do if starts(w, text) then add(w) end end
    elseif c.name == "help" then
      for _, d in ipairs(commands.list) do if starts(d.name, text) then add(d.name) end end
    elseif c.name == "case" and R.listdir then
      for _, dir in ipairs(ttail.case_path()) do
        for _, f in ipairs(R.listdir(dir)) do
          local name = f:match("^(.+)%.lua$")
          if name and starts(name, text) then add(name) end
        end
      end
    end
    if c.choices or c.name == "help" or c.name == "case" then
      table.sort(out)
      local uniq = {}
      for _, s in ipairs(out) do if uniq[#uniq] ~= s then uniq[#uniq + 1] = s end end
      return uniq
    end
  end

  local path, sep, last = text:match("^([%a_][%w_%.:]-)([%.:])([%w_]*)$")
  if path then
    local v = _G
    for seg in path:gmatch("[^%.:]+") do
      v = index(v, seg)
      if v == nil then return out end
    end
    for k in pairs(names(v, {}, 0)) do
      if starts(k, last) then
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
