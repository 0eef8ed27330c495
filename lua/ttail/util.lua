-- Small helpers shared by the Lua half of the library.
local U = {}

--- U.plain(v): a deep copy of v made with next, so that no metamethod of
--- the caller's (__index, __pairs, __len) runs while it is walked; the copy
--- has no metatables, and cycles stay cycles.
function U.plain(v, seen)
  if type(v) ~= "table" then return v end
  seen = seen or {}
  if seen[v] then return seen[v] end
  local t = {}
  seen[v] = t
  for k, x in next, v do t[U.plain(k, seen)] = U.plain(x, seen) end
  return t
end

return U
