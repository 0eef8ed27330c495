-- Lua errors raised inside C bindings must not leak: temporaries belong to
-- userdata. Many failing calls, then the process's resident memory must
-- not have grown with them. (Under --enable-sanitizers, LeakSanitizer also
-- checks every C allocation at exit.)
local t = require("ttail.tap").new()

local function rss_kib()
  local f = io.open("/proc/self/status", "r")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return tonumber(s:match("VmRSS:%s*(%d+)"))
end

-- Each entry fails inside C after argument parsing started.
local failing = {
  { "ttail.model: unknown option", function() ttail.model{ name = "x", colour = 1 } end },
  { "ttail.model: bref must be positive", function() ttail.model{ bref = -1 } end },
  { "ttail.model: name of the wrong type", function() ttail.model{ name = {} } end },
}
if type(ttail.matrix) == "function" then
  failing[#failing + 1] = { "ttail.matrix: ragged rows", function() ttail.matrix{ { 1, 2 }, { 3 } } end }
  failing[#failing + 1] = { "ttail.matrix: non-number entry",
    function() ttail.matrix{ { 1, 2 }, { 3, "x" } } end }
end
if type(ttail.cmatrix) == "function" then
  failing[#failing + 1] = { "ttail.cmatrix: bad size", function() ttail.cmatrix(-1, 2) end }
end

local methods = getmetatable(ttail.model{}).methods
if methods.surface then
  local m = ttail.model{}
  local le = { { 0, 0, 0 }, { 0, 1, 0 } }
  failing[#failing + 1] = { "m:surface: fractions of the wrong length", function()
    m:surface{ "s", le = le, chord = { 1, 1 }, nspan = 4, nchord = 2, span_frac = { 0, 0.5, 1 } } end }
  failing[#failing + 1] = { "m:surface: a fraction that is not a number", function()
    m:surface{ "s", le = le, chord = { 1, 1 }, nspan = 2, nchord = 2, chord_frac = { 0, "x", 1 } } end }
  failing[#failing + 1] = { "m:surface: cosine spacing and fractions", function()
    m:surface{ "s", le = le, chord = { 1, 1 }, nspan = 2, nchord = 2, span_frac = { 0, 0.5, 1 },
      span_spacing = "cosine" } end }
end

for _, f in ipairs(failing) do
  t:ok(not pcall(f[2]), f[1] .. " raises")
end

local function hammer(n)
  for _ = 1, n do
    for _, f in ipairs(failing) do pcall(f[2]) end
  end
  collectgarbage()
  collectgarbage()
end

-- AddressSanitizer keeps freed memory in quarantine, so resident memory
-- grows without a leak; its LeakSanitizer checks at exit instead.
local function asan()
  local f = io.open("/proc/self/maps", "r")
  if not f then return false end
  local s = f:read("a")
  f:close()
  return s:find("libasan", 1, true) ~= nil
end

hammer(2000)          -- warm up allocator and Lua's own structures
local before = rss_kib()
if not before then
  t:skip("memory stays flat over failing binding calls", "no /proc/self/status")
elseif asan() then
  hammer(2000)
  t:skip("memory stays flat over failing binding calls", "AddressSanitizer build: LeakSanitizer checks")
else
  local n = 100000
  hammer(n)
  local grown = rss_kib() - before
  -- a leak of even 16 bytes per failing call would add 1.6 MB per entry
  t:ok(grown < 1024, ("memory stays flat over %d failing binding calls"):format(n * #failing),
    ("resident memory grew by %d KiB"):format(grown))
end
local lua_kib = collectgarbage("count")
t:ok(lua_kib < 4096, "Lua heap stays small", ("%.0f KiB"):format(lua_kib))

t:done()
