-- The Lua half of the ttail module: extends the table built in C.
local M = ...

local function split_path(s)
  local dirs = {}
  for d in (s or ""):gmatch("[^:]+") do dirs[#dirs + 1] = d end
  return dirs
end

local function exists(path)
  local f = io.open(path, "r")
  if f then f:close() return true end
  return false
end

--- Directories searched by ttail.case, in order.
function M.case_path()
  local dirs = split_path(os.getenv("TTAIL_PATH"))
  dirs[#dirs + 1] = M.srcdir .. "/cases"
  dirs[#dirs + 1] = M.datadir .. "/cases"
  return dirs
end

--- Load cases/NAME.lua and return the model it returns (extra arguments are
--- passed to the case chunk as `...`).
function M.case(name, ...)
  if type(name) ~= "string" then
    error("ttail.case: NAME must be a string", 2)
  end
  local tried = {}
  for _, d in ipairs(M.case_path()) do
    local path = d .. "/" .. name .. ".lua"
    if exists(path) then
      local chunk, err = loadfile(path)
      if not chunk then error(err, 0) end
      return chunk(...)
    end
    tried[#tried + 1] = d
  end
  error(("ttail.case: no case '%s' (searched %s)"):format(name, table.concat(tried, ", ")), 2)
end

return M
