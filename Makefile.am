# ttail: the top-level build. Each engine area keeps its sources, Lua files
# and tests in its own fragment under mk/, so work on one area never edits
# another's lists.
ACLOCAL_AMFLAGS = -I m4

bin_PROGRAMS = ttail
noinst_LIBRARIES = libttail.a
check_PROGRAMS =
TESTS =
EXTRA_DIST = build-aux/embed.awk README.md LICENSE quickstart
BENCH_LUA =
LUA_FILES =
CASE_FILES =
dist_man_MANS =

AM_CFLAGS = -std=gnu11 -Wall -Wextra $(OPENMP_CFLAGS) $(SAN_CFLAGS) \
	$(LUA_CFLAGS) $(READLINE_CFLAGS) $(CURSES_CFLAGS)
AM_CPPFLAGS = -I$(top_srcdir)/src -I$(top_builddir)/src \
	-DTT_SRCDIR='"$(abs_top_srcdir)"' -DTT_DATADIR='"$(pkgdatadir)"'
AM_LDFLAGS = $(OPENMP_CFLAGS) $(SAN_CFLAGS)
ENGINE_LIBS = libttail.a $(LUA_LIBS) $(READLINE_LIBS) $(CURSES_LIBS) $(LAPACK_LIBS) -lm

libttail_a_SOURCES = src/error.c src/error.h src/linalg.c src/linalg.h

ttail_SOURCES = src/main.c
nodist_ttail_SOURCES = src/embedded_lua.c
ttail_LDADD = $(ENGINE_LIBS)
BUILT_SOURCES = src/embedded_lua.c
CLEANFILES = src/embedded_lua.c

include $(srcdir)/mk/program.am
include $(srcdir)/mk/linalg.am
include $(srcdir)/mk/plot.am
include $(srcdir)/mk/structure.am
include $(srcdir)/mk/aero.am
include $(srcdir)/mk/flutter.am
include $(srcdir)/mk/uvlm.am
include $(srcdir)/mk/csir.am
include $(srcdir)/mk/docs.am

# The Lua library is compiled into the binary (the program works uninstalled,
# from any directory) and also installed for reading and reuse.
src/embedded_lua.c: $(LUA_FILES) $(srcdir)/build-aux/embed.awk
	$(AM_V_GEN)files=; for f in $(LUA_FILES); do files="$$files $(srcdir)/$$f"; done; \
	$(AWK) -f $(srcdir)/build-aux/embed.awk $$files > $@.tmp && mv $@.tmp $@

luadir = $(pkgdatadir)/lua
dist_lua_DATA = $(LUA_FILES)
casesdir = $(pkgdatadir)/cases
dist_cases_DATA = $(CASE_FILES)

TEST_EXTENSIONS = .lua .sh
LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
LUA_LOG_DRIVER = $(LOG_DRIVER)
SH_LOG_DRIVER = $(LOG_DRIVER)
LUA_LOG_COMPILER = $(builddir)/ttail
SH_LOG_COMPILER = $(SHELL)
AM_TESTS_ENVIRONMENT = TTAIL='$(abs_builddir)/ttail' MANDOC='$(MANDOC)' GNUPLOT='$(GNUPLOT)' \
	TMUX_PROG='$(TMUX)' top_srcdir='$(abs_top_srcdir)' top_builddir='$(abs_top_builddir)' \
	TTAIL_PATH='$(abs_top_srcdir)/cases' OMP_NUM_THREADS=2; \
	export TTAIL MANDOC GNUPLOT TMUX_PROG top_srcdir top_builddir TTAIL_PATH OMP_NUM_THREADS;
EXTRA_DIST += $(TESTS) $(BENCH_LUA)

# Benchmarks print their figures; they are not part of make check.
bench: ttail
	@for b in $(BENCH_LUA); do echo "== $$b"; $(builddir)/ttail $(srcdir)/$$b || exit 1; done
.PHONY: bench
