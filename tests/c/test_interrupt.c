/* Ctrl-C while a chunk runs (tt_repl_docall): an engine loop polling
 * TT_CHECK_INTERRUPT unwinds with TT_EINTR and becomes the Lua error
 * "interrupted", Lua code is stopped by the hook, and the next chunk runs
 * normally. SIGINT is sent by the process to itself, as the terminal would. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <lua.h>
#include <lauxlib.h>
#include <lualib.h>
#include "core/error.h"
#include "lua/lutil.h"
#include "app/repl.h"

static int n_test, n_failed;

static void ok(int cond, const char *name, const char *diag)
{
    n_test++;
    printf("%s %d - %s\n", cond ? "ok" : "not ok", n_test, name);
    if (!cond) {
        n_failed++;
        if (diag) printf("# %s\n", diag);
    }
    fflush(stdout);
}

/* An engine loop the way the flutter sweeps are written: it polls the
 * interrupt flag and returns TT_EINTR. The user "presses Ctrl-C" after
 * `at` iterations. */
static long iterations;

static int engine_sweep(long at, tt_err *err)
{
    for (iterations = 0;; iterations++) {
        if (iterations == at) kill(getpid(), SIGINT);
        TT_CHECK_INTERRUPT(err);
        if (iterations > 100000000L) return TT_ERR(err, TT_ECONV, "never interrupted");
    }
}

static int l_sweep(lua_State *L)
{
    tt_err err;
    tt_err_clear(&err);
    if (engine_sweep((long)luaL_checkinteger(L, 1), &err) != TT_OK) return tt_l_fail(L, "sweep", &err);
    lua_pushboolean(L, 1);
    return 1;
}

static int l_sigint(lua_State *L)
{
    (void)L;
    kill(getpid(), SIGINT);
    return 0;
}

static int run(lua_State *L, const char *chunk, const char **msg)
{
    int status = luaL_loadstring(L, chunk);
    if (status == LUA_OK) status = tt_repl_docall(L, 0, 0, 0);
    *msg = status == LUA_OK ? "" : lua_tostring(L, -1);
    return status;
}

int main(void)
{
    lua_State *L = luaL_newstate();
    luaL_openlibs(L);
    lua_register(L, "sweep", l_sweep);
    lua_register(L, "sigint", l_sigint);
    const char *msg;

    int status = run(L, "sweep(1000)", &msg);
    ok(status == LUA_ERRRUN && strstr(msg, "interrupted") != NULL,
       "SIGINT during a C loop: TT_CHECK_INTERRUPT unwinds, Lua sees 'interrupted'", msg);
    ok(iterations == 1000, "the C loop stopped at the first poll after the signal", NULL);
    lua_settop(L, 0);

    tt_interrupt_clear();
    status = run(L, "local n = 0 for i = 1, 1e5 do n = n + i end x = n", &msg);
    ok(status == LUA_OK, "the next chunk runs normally once the flag is cleared", msg);
    lua_settop(L, 0);

    status = run(L, "sigint() while true do end", &msg);
    ok(status == LUA_ERRRUN && strstr(msg, "interrupted") != NULL,
       "SIGINT during Lua code: the hook raises 'interrupted'", msg);
    ok(tt_interrupt_pending(), "the engine flag is raised too", NULL);
    lua_settop(L, 0);

    tt_interrupt_clear();
    status = run(L, "y = 0 for i = 1, 1e5 do y = y + 1 end", &msg);
    ok(status == LUA_OK, "no stale hook after an interrupted chunk", msg);
    lua_settop(L, 0);

    struct sigaction sa;
    sigaction(SIGINT, NULL, &sa);
    ok(sa.sa_handler == SIG_DFL, "outside the REPL, SIGINT is back to its default between chunks", NULL);

    lua_close(L);
    printf("1..%d\n", n_test);
    return n_failed ? 1 : 0;
}
