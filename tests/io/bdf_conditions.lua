-- The cases written to tests/data/*.bdf and the flutter conditions of
-- each (shared by tests/data/write_decks.lua and tests/io/bdf_cases.lua).
return {
  { case = "canonical_ttail", flutter = { rho = 1.225, V = { from = 100, to = 260, step = 5 } } },
  { case = "goland", flutter = { rho = 1.02, V = { from = 50, to = 300, step = 5 } } },
  { case = "windtunnel_ttail", flutter = { rho = 1.0757, V = { from = 5, to = 100, step = 1 }, nmodes = 3 } },
}
