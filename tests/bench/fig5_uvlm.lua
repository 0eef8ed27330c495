-- Bench: the figure-5 sweep of tests/bench/fig5_csir.lua with the
-- linearised UVLM (19 incidences, floor on and off, 53 speeds, first call
-- included). Target: at most 30 s wall on 2 cores.
arg = { "uvlm" }
dofile(ttail.srcdir .. "/tests/bench/fig5_csir.lua")
