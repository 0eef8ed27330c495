/* The ttail module: constructors and free functions from every binding file,
 * the session options, and the Lua half of the library (lua/, embedded). */
#include <string.h>
#include <unistd.h>
#include <lua.h>
#include <lauxlib.h>
#include "config.h"
#include "embedded.h"
#include "lbind.h"
#include "lutil.h"

static const struct tt_embedded *find_embedded(const char *name)
{
    for (const struct tt_embedded *e = tt_embedded_lua; e->module; e++)
        if (strcmp(e->module, name) == 0) return e;
    return NULL;
}

static int load_embedded(lua_State *L, const struct tt_embedded *e)
{
    const char *rel = strstr(e->path, "lua/");
    lua_pushfstring(L, "@%s", rel ? rel : e->path);
    int rc = luaL_loadbuffer(L, e->source, strlen(e->source), lua_tostring(L, -1));
    lua_remove(L, -2);
    return rc;
}

/* package.searchers entry: modules compiled into the binary. */
static int search_embedded(lua_State *L)
{
    const char *name = luaL_checkstring(L, 1);
    const struct tt_embedded *e = find_embedded(name);
    if (!e) {
        lua_pushfstring(L, "no embedded module '%s'", name);
        return 1;
    }
    if (load_embedded(L, e) != LUA_OK) return lua_error(L);
    lua_pushstring(L, e->path);
    return 2;
}

static void add_searcher(lua_State *L)
{
    lua_getglobal(L, "package");
    if (!lua_istable(L, -1)) { lua_pop(L, 1); return; }
    lua_getfield(L, -1, "searchers");
    /* Second place: after preload, before the file system, so the library
     * always matches the binary. */
    lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = n; i >= 2; i--) {
        lua_geti(L, -1, i);
        lua_seti(L, -2, i + 1);
    }
    lua_pushcfunction(L, search_embedded);
    lua_seti(L, -2, 2);
    lua_pop(L, 2);
}

/* The one table of session defaults: ttail.options starts from it, the
 * REPL shows and documents the values from there, and the methods fall
 * back on it when a key is cleared. A NULL text is a boolean. */
static const struct session_default {
    const char *key, *text;
    int on;
} session_defaults[] = {
    { "floor", NULL, 0 }, { "quadratic", NULL, 1 }, { "chordwise", NULL, 1 },
    { "method", "dlm", 0 }, { "solver", "pk", 0 },
    { NULL, NULL, 0 } };

static const struct session_default *session_default(const char *key)
{
    for (const struct session_default *d = session_defaults; d->key; d++)
        if (strcmp(d->key, key) == 0) return d;
    return NULL;
}

int tt_l_option_bool(lua_State *L, const char *key)
{
    const struct session_default *d = session_default(key);
    return tt_l_session_bool(L, key, d ? d->on : 0);
}

const char *tt_l_option_str(lua_State *L, const char *key)
{
    const struct session_default *d = session_default(key);
    return tt_l_session_str(L, key, d ? d->text : NULL);
}

/* Half the physical memory, in bytes: a case that would need more is refused
 * with a message rather than left to the OOM killer. */
static double default_memory_limit(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? 0.5 * (double)pages * (double)size : 4.0 * 1073741824.0;
}

static void new_options(lua_State *L, int mod)
{
    /* Session toggles; the REPL commands and scripts change them. */
    lua_newtable(L);
    for (const struct session_default *d = session_defaults; d->key; d++) {
        if (d->text) lua_pushstring(L, d->text);
        else lua_pushboolean(L, d->on);
        lua_setfield(L, -2, d->key);
    }
    lua_pushnumber(L, default_memory_limit());
    lua_setfield(L, -2, "memory_limit");
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, "ttail.options");
    lua_setfield(L, mod, "options");
}

int luaopen_ttail(lua_State *L)
{
    add_searcher(L);
    lua_newtable(L);
    int mod = lua_gettop(L);
    static const char *const fields[][2] = {
        { "version", PACKAGE_VERSION }, { "srcdir", TT_SRCDIR }, { "datadir", TT_DATADIR } };
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        lua_pushstring(L, fields[i][1]);
        lua_setfield(L, mod, fields[i][0]);
    }
    new_options(L, mod);
    tt_l_methods_open(L, mod);
    tt_l_matrix_open(L, mod);
    tt_l_plot_open(L, mod);
    tt_l_model_open(L, mod);
    tt_l_flutter_open(L, mod);
    tt_l_bdf_open(L, mod);
    tt_l_proc_open(L, mod);

    const struct tt_embedded *init = find_embedded("ttail.init");
    if (init) {
        if (load_embedded(L, init) != LUA_OK) return lua_error(L);
        lua_pushvalue(L, mod);
        lua_call(L, 1, 0);
    }
    lua_settop(L, mod);
    return 1;
}
