-- Seeds for the f06 reader's fuzz target: FLUTTER SUMMARY files of a small
-- system in both layouts (PKNL for p-k, KE for the k method), written into
-- the directory given as the argument.
local dir = assert(..., "usage: ttail tests/fuzz/f06_seeds.lua DIR")
local M, K = ttail.matrix{ { 1, 0 }, { 0, 1 } }, ttail.matrix{ { 100, 0 }, { 0, 400 } }
local function Q(k) return ttail.cmatrix{ { { 0, -0.05 * k }, 0.2 }, { -0.2, { 0, -0.05 * k } } } end
for _, solver in ipairs{ "pk", "k" } do
  local o = { M = M, K = K, Q = Q, rho = 1.225, solver = solver, progress = false,
              V = { from = 20, to = 50, step = 10 } }
  assert(ttail.flutter(o):write(dir .. "/seed-" .. solver .. ".f06", "f06"))
end
