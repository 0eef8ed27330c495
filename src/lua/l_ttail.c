/* The ttail module: constructors and free functions from every binding file,
 * the session options, and the Lua half of the library (lua/, embedded). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/resource.h>
#include <lua.h>
#include <lauxlib.h>
#include "config.h"
#include "embedded.h"
#include "lbind.h"
#include "lutil.h"
#include "core/error.h"
#include "flutter/flutter.h"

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

/* ---- the session: ttail.options ----
 *
 * ttail.options is a proxy: reads go to a store table, every write is
 * checked against the one table of session keys below (an unknown key or a
 * wrong value raises an error naming it), and `nil` restores the default.
 * m:flutter and m:gaf take what the caller leaves out from here
 * (tt_l_session_apply). */

enum session_kind {
    S_BOOL, S_METHOD, S_SOLVER, S_ANGLE, S_INCIDENCE, S_MACH, S_RHO, S_ALTITUDE, S_RANGE,
    S_NMODES, S_JUNCTION, S_CASE, S_CASEOPTS, S_POSITIVE };

/* A NULL text with kind S_BOOL is a boolean default `on`; num is a number
 * default (has_num); the V default is the range {from, to, step}. */
static const struct session_key {
    const char *key;
    enum session_kind kind;
    const char *text;
    int on, has_num;
    double num;
} session_keys[] = {
    { "floor", S_BOOL, NULL, 0, 0, 0 }, { "quadratic", S_BOOL, NULL, 1, 0, 0 },
    { "chordwise", S_BOOL, NULL, 1, 0, 0 }, { "method", S_METHOD, "dlm", 0, 0, 0 },
    { "solver", S_SOLVER, "pk", 0, 0, 0 },
    { "incidence", S_INCIDENCE, NULL, 0, 1, 0 }, { "aoa", S_ANGLE, NULL, 0, 1, 0 },
    { "mach", S_MACH, NULL, 0, 1, 0 },
    { "rho", S_RHO, NULL, 0, 1, 1.225 },         /* ISA sea level */
    { "altitude", S_ALTITUDE, NULL, 0, 0, 0 },
    { "V", S_RANGE, NULL, 0, 0, 0 }, { "nmodes", S_NMODES, NULL, 0, 0, 0 },
    { "junction", S_JUNCTION, NULL, 0, 0, 0 },
    { "case", S_CASE, NULL, 0, 0, 0 }, { "case_options", S_CASEOPTS, NULL, 0, 0, 0 },
    { "memory_limit", S_POSITIVE, NULL, 0, 0, 0 },
    { "error", S_BOOL, NULL, 0, 0, 0 },
    { NULL, 0, NULL, 0, 0, 0 } };

/* The default speed range of m:flutter {from, to, step} [m/s]. */
static const double default_V[3] = { 10, 400, 10 };

static const char *const junctions[] = { "flat", "extend", "exact", NULL };

static const struct session_key *session_key(const char *key)
{
    for (const struct session_key *d = session_keys; d->key; d++)
        if (strcmp(d->key, key) == 0) return d;
    return NULL;
}

int tt_l_option_bool(lua_State *L, const char *key)
{
    const struct session_key *d = session_key(key);
    return tt_l_session_bool(L, key, d ? d->on : 0);
}

const char *tt_l_option_str(lua_State *L, const char *key)
{
    const struct session_key *d = session_key(key);
    return tt_l_session_str(L, key, d ? d->text : NULL);
}

/* Half the physical memory, in bytes: a case that would need more is refused
 * with a message rather than left to the OOM killer. */
static double default_memory_limit(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? 0.5 * (double)pages * (double)size : 4.0 * 1073741824.0;
}

static void push_range(lua_State *L, const double r[3])
{
    static const char *const names[] = { "from", "to", "step" };
    lua_createtable(L, 0, 3);
    for (int i = 0; i < 3; i++) {
        lua_pushnumber(L, r[i]);
        lua_setfield(L, -2, names[i]);
    }
}

static void push_default(lua_State *L, const struct session_key *d)
{
    if (d->kind == S_BOOL) lua_pushboolean(L, d->on);
    else if (d->text) lua_pushstring(L, d->text);
    else if (d->has_num) lua_pushnumber(L, d->num);
    else if (d->kind == S_RANGE) push_range(L, default_V);
    else if (d->kind == S_POSITIVE) lua_pushnumber(L, default_memory_limit());
    else lua_pushnil(L);
}

static int bad_value(lua_State *L, const char *key, const char *want, int v)
{
    if (lua_type(L, v) == LUA_TSTRING)
        return luaL_error(L, "ttail.options: option '%s' must be %s (got \"%s\")", key, want,
                          lua_tostring(L, v));
    if (lua_type(L, v) == LUA_TNUMBER) {
        char buf[32];
        return luaL_error(L, "ttail.options: option '%s' must be %s (got %s)", key, want,
                          tt_l_numstr(buf, lua_tonumber(L, v)));
    }
    return luaL_error(L, "ttail.options: option '%s' must be %s (got %s)", key, want,
                      luaL_typename(L, v));
}

static double number_in(lua_State *L, const char *key, int v, double lo, double hi, const char *want)
{
    if (lua_type(L, v) != LUA_TNUMBER) bad_value(L, key, want, v);
    double x = lua_tonumber(L, v);
    if (!(x >= lo && x <= hi)) bad_value(L, key, want, v);
    return x;
}

/* V = {from=, to=, step=} or a list of speeds [m/s]: pushes a copy. */
static void check_range(lua_State *L, int v)
{
    const char *want = "{from = V0, to = V1, step = dV} or a list of speeds in m/s";
    if (!lua_istable(L, v)) bad_value(L, "V", want, v);
    if (lua_rawlen(L, v) > 0) {
        lua_Integer n = (lua_Integer)lua_rawlen(L, v);
        lua_createtable(L, (int)n, 0);
        for (lua_Integer i = 1; i <= n; i++) {
            lua_rawgeti(L, v, i);
            number_in(L, "V", lua_gettop(L), TT_L_V_MIN, TT_L_V_MAX, want);
            lua_rawseti(L, -2, i);
        }
        return;
    }
    double r[3];
    static const char *const names[] = { "from", "to", "step" };
    for (int i = 0; i < 3; i++) {
        lua_getfield(L, v, names[i]);
        r[i] = number_in(L, "V", lua_gettop(L), i < 2 ? TT_L_V_MIN : 1e-9, TT_L_V_MAX, want);
        lua_pop(L, 1);
    }
    lua_pushnil(L);
    while (lua_next(L, v)) {
        lua_pop(L, 1);
        const char *k = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "?";
        if (strcmp(k, "from") && strcmp(k, "to") && strcmp(k, "step"))
            luaL_error(L, "ttail.options: option 'V': unknown field '%s' (known: from, to, step)", k);
    }
    if (!(r[1] > r[0])) luaL_error(L, "ttail.options: option 'V': 'to' must exceed 'from'");
    push_range(L, r);
}

/* incidence = deg | {SURFACE = deg}: pushes the value (a copy of a table).
 * The surfaces are checked by the analysis, which has the model. */
static void check_incidence(lua_State *L, int v)
{
    const char *want = "a number of degrees or a table {SURFACE = deg}";
    if (lua_type(L, v) == LUA_TNUMBER) {
        number_in(L, "incidence", v, -TT_L_ANGLE_MAX, TT_L_ANGLE_MAX, "an angle in degrees within 30");
        lua_pushvalue(L, v);
        return;
    }
    if (!lua_istable(L, v)) bad_value(L, "incidence", want, v);
    lua_newtable(L);
    lua_pushnil(L);
    while (lua_next(L, v)) {
        if (lua_type(L, -2) != LUA_TSTRING) bad_value(L, "incidence", want, v);
        number_in(L, "incidence", lua_gettop(L), -TT_L_ANGLE_MAX, TT_L_ANGLE_MAX,
                  "an angle in degrees within 30 per surface");
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
}

/* case_options = {KEY = number | string | boolean}: pushes a copy. */
static void check_caseopts(lua_State *L, int v)
{
    const char *want = "a table {KEY = value} of the case's options";
    if (!lua_istable(L, v)) bad_value(L, "case_options", want, v);
    lua_newtable(L);
    lua_pushnil(L);
    while (lua_next(L, v)) {
        int t = lua_type(L, -1);
        if (lua_type(L, -2) != LUA_TSTRING || (t != LUA_TNUMBER && t != LUA_TSTRING && t != LUA_TBOOLEAN))
            bad_value(L, "case_options", want, v);
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
}

static void check_choice(lua_State *L, const char *key, int v, int ok, const char *list)
{
    if (lua_type(L, v) != LUA_TSTRING || !ok) {
        char want[160];
        snprintf(want, sizeof want, "one of %s", list);
        bad_value(L, key, want, v);
    }
    lua_pushvalue(L, v);
}

static const char *method_list(lua_State *L)
{
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int i = 0; ; i++) {
        lua_getfield(L, LUA_REGISTRYINDEX, "ttail.methods");
        int t = lua_rawgeti(L, -1, i + 1);
        if (t != LUA_TTABLE) { lua_pop(L, 2); break; }
        lua_getfield(L, -1, "name");
        const char *n = lua_tostring(L, -1);
        lua_pop(L, 3);
        if (i) luaL_addstring(&b, ", ");
        luaL_addstring(&b, n ? n : "?");
    }
    luaL_pushresult(&b);
    return lua_tostring(L, -1);
}

/* Pushes the checked value v of key d (v is not nil). */
static void check_value(lua_State *L, const struct session_key *d, int v)
{
    const char *k = d->key;
    switch (d->kind) {
    case S_BOOL:
        if (!lua_isboolean(L, v)) bad_value(L, k, "true or false", v);
        lua_pushvalue(L, v);
        break;
    case S_METHOD:
        check_choice(L, k, v, lua_type(L, v) == LUA_TSTRING && tt_l_method_find(lua_tostring(L, v)),
                     method_list(L));
        break;
    case S_SOLVER:
        check_choice(L, k, v, lua_type(L, v) == LUA_TSTRING && tt_flutter_solver_from_name(lua_tostring(L, v)) >= 0,
                     "pk, pkb, k, ke, g, eig, pknl");
        break;
    case S_JUNCTION: {
        int ok = 0;
        for (int i = 0; junctions[i] && lua_type(L, v) == LUA_TSTRING; i++)
            ok = ok || strcmp(junctions[i], lua_tostring(L, v)) == 0;
        check_choice(L, k, v, ok, "flat, extend, exact (nil: the method's own)");
        break;
    }
    case S_ANGLE:
        number_in(L, k, v, -TT_L_ANGLE_MAX, TT_L_ANGLE_MAX, "an angle in degrees within 30");
        lua_pushvalue(L, v);
        break;
    case S_INCIDENCE: check_incidence(L, v); break;
    case S_MACH: number_in(L, k, v, 0, 0.99, "a Mach number in [0, 0.99]"); lua_pushvalue(L, v); break;
    case S_RHO:
        number_in(L, k, v, TT_L_RHO_MIN, TT_L_RHO_MAX, "a density in kg/m3");
        lua_pushvalue(L, v);
        break;
    case S_ALTITUDE: {
        tt_isa a;
        tt_err err;
        tt_err_clear(&err);
        double h = number_in(L, k, v, -1e5, 1e6, "an altitude in m");
        if (tt_isa_eval(h, &a, &err)) luaL_error(L, "ttail.options: option 'altitude': %s", err.msg);
        lua_pushvalue(L, v);
        break;
    }
    case S_RANGE: check_range(L, v); break;
    case S_NMODES:
        if (!lua_isinteger(L, v) || lua_tointeger(L, v) < 1 || lua_tointeger(L, v) > 1000)
            bad_value(L, k, "a whole number of modes >= 1", v);
        lua_pushvalue(L, v);
        break;
    case S_CASE:
        if (lua_type(L, v) != LUA_TSTRING) bad_value(L, k, "a case name", v);
        lua_pushvalue(L, v);
        break;
    case S_CASEOPTS: check_caseopts(L, v); break;
    case S_POSITIVE: number_in(L, k, v, 1e-300, HUGE_VAL, "a positive number"); lua_pushvalue(L, v); break;
    }
}

static int known_keys(lua_State *L)
{
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (const struct session_key *d = session_keys; d->key; d++) {
        if (d != session_keys) luaL_addstring(&b, ", ");
        luaL_addstring(&b, d->key);
    }
    luaL_pushresult(&b);
    return 1;
}

/* __newindex(proxy, key, value): check, store; nil restores the default. */
static int options_set(lua_State *L)
{
    const char *key = lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : NULL;
    const struct session_key *d = key ? session_key(key) : NULL;
    if (!d) {
        known_keys(L);
        if (!key) return luaL_error(L, "ttail.options: option names are strings (got %s; known: %s)",
                                    luaL_typename(L, 2), lua_tostring(L, -1));
        return luaL_error(L, "ttail.options: unknown option '%s' (known: %s)", key, lua_tostring(L, -1));
    }
    lua_getmetatable(L, 1);
    lua_getfield(L, -1, "__index");
    int store = lua_gettop(L);
    if (lua_isnil(L, 3)) push_default(L, d);
    else check_value(L, d, 3);
    lua_setfield(L, store, key);
    /* one density: a value of rho clears altitude and the other way round */
    int rho = d->kind == S_RHO, alt = d->kind == S_ALTITUDE;
    if ((rho || alt) && !lua_isnil(L, 3)) {
        lua_pushnil(L);
        lua_setfield(L, store, rho ? "altitude" : "rho");
    } else if (rho || alt) {
        if (lua_getfield(L, store, rho ? "altitude" : "rho") == LUA_TNIL) {
            push_default(L, session_key("rho"));
            lua_setfield(L, store, "rho");
        }
    }
    return 0;
}

static int options_next(lua_State *L)
{
    lua_settop(L, 2);
    if (lua_next(L, 1)) return 2;
    lua_pushnil(L);
    return 1;
}

/* __pairs: the stored values, for `for k, v in pairs(ttail.options)`. */
static int options_pairs(lua_State *L)
{
    lua_getmetatable(L, 1);
    lua_pushcfunction(L, options_next);
    lua_getfield(L, -2, "__index");
    lua_pushnil(L);
    return 3;
}

static int options_tostring(lua_State *L)
{
    lua_pushliteral(L, "ttail.options");
    return 1;
}

static void new_options(lua_State *L, int mod)
{
    lua_newtable(L);                    /* the proxy */
    lua_createtable(L, 0, 6);           /* its metatable */
    lua_newtable(L);                    /* the store */
    for (const struct session_key *d = session_keys; d->key; d++) {
        push_default(L, d);
        lua_setfield(L, -2, d->key);
    }
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, options_set);
    lua_setfield(L, -2, "__newindex");
    lua_pushcfunction(L, options_pairs);
    lua_setfield(L, -2, "__pairs");
    lua_pushcfunction(L, options_tostring);
    lua_setfield(L, -2, "__tostring");
    lua_pushliteral(L, "ttail.options");
    lua_setfield(L, -2, "__name");
    lua_pushboolean(L, 0);
    lua_setfield(L, -2, "__metatable");
    lua_setmetatable(L, -2);
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, "ttail.options");
    lua_setfield(L, mod, "options");
}

/* ---- the session in m:flutter and m:gaf ---- */

/* Sets t[key] = ttail.options[key] when t (at idx) has no key and the
 * session value is not nil. */
static void take(lua_State *L, int idx, const char *key)
{
    if (lua_getfield(L, idx, key) != LUA_TNIL) { lua_pop(L, 1); return; }
    lua_pop(L, 1);
    lua_getfield(L, LUA_REGISTRYINDEX, "ttail.options");
    lua_getfield(L, -1, key);
    lua_remove(L, -2);
    if (lua_isnil(L, -1)) { lua_pop(L, 1); return; }
    lua_setfield(L, idx, key);
}

static int has(lua_State *L, int idx, const char *key)
{
    int t = lua_getfield(L, idx, key);
    lua_pop(L, 1);
    return t != LUA_TNIL;
}

void tt_l_session_apply(lua_State *L, int idx, int flutter, const char *method)
{
    idx = lua_absindex(L, idx);
    lua_newtable(L);
    lua_pushnil(L);
    while (lua_next(L, idx)) {          /* a copy: the caller's table stays as it was */
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
    int t = lua_gettop(L);
    /* an option table with metamethods keeps them: its __index still answers */
    if (lua_getmetatable(L, idx)) lua_setmetatable(L, t);
    static const char *const common[] = { "incidence", "aoa", "mach", "nmodes", NULL };
    for (int i = 0; common[i]; i++) take(L, t, common[i]);
    if (flutter) {
        take(L, t, "V");
        if (!has(L, t, "rho") && !has(L, t, "altitude")) {
            take(L, t, "altitude");
            if (!has(L, t, "altitude")) take(L, t, "rho");
        }
        /* the junction remedy belongs to the vortex lattice of uvlm */
        if (method && strcmp(method, "uvlm") == 0) take(L, t, "junction");
    }
    lua_replace(L, idx);
}


/* ttail.flutter.provenance(model, options) is kept in the registry while
 * the method runs, then tag(result, it) files it with the result: a
 * failure unwinds past the second step and leaves only a stale entry that
 * the next run overwrites. */
int tt_l_session_flutter(lua_State *L, lua_CFunction run)
{
    lua_settop(L, 2);
    tt_l_checkmodel(L, 1);      /* a closed model is reported here, not inside the provenance */
    tt_l_require(L, "ttail.flutter");
    lua_getfield(L, -1, "provenance");
    lua_pushvalue(L, 1);
    lua_pushvalue(L, 2);
    lua_call(L, 2, 1);
    lua_setfield(L, LUA_REGISTRYINDEX, "ttail.provenance");
    lua_settop(L, 2);
    int n = run(L);
    if (n < 1 || !luaL_testudata(L, -n, TT_FLUTTER_MT)) return n;
    int r = lua_gettop(L) - n + 1;
    tt_l_require(L, "ttail.flutter");
    lua_getfield(L, -1, "tag");
    lua_remove(L, -2);
    lua_pushvalue(L, r);
    lua_getfield(L, LUA_REGISTRYINDEX, "ttail.provenance");
    lua_call(L, 2, 0);
    lua_pushnil(L);
    lua_setfield(L, LUA_REGISTRYINDEX, "ttail.provenance");
    return n;
}

/* ttail.isatty(["stdin"|"stdout"|"stderr"]): is that stream a terminal
 * (stderr by default: where progress goes). */
static int l_isatty(lua_State *L)
{
    static const char *const names[] = { "stdin", "stdout", "stderr", NULL };
    int i = luaL_checkoption(L, 1, "stderr", names);
    lua_pushboolean(L, isatty(i == 0 ? STDIN_FILENO : i == 1 ? STDOUT_FILENO : STDERR_FILENO));
    return 1;
}

/* A directory handle owned by a userdata, closed by __gc even when a Lua
 * error unwinds the listing. */
static int dir_close(lua_State *L)
{
    DIR **d = luaL_checkudata(L, 1, "ttail.dir");
    if (*d) closedir(*d);
    *d = NULL;
    return 0;
}

/* ttail.rusage() -> { wall = monotonic seconds, cpu = user + system seconds
 * of every thread, cpu_children = the same of the child processes waited
 * for (a study's workers), maxrss = peak resident memory in bytes }. */
static int l_rusage(lua_State *L)
{
    struct rusage ru, kids;
    struct timespec ts;
    if (getrusage(RUSAGE_SELF, &ru) != 0 || getrusage(RUSAGE_CHILDREN, &kids) != 0 ||
        clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return luaL_error(L, "ttail.rusage: the system gave no figures");
#define SECONDS(t) ((double)(t).tv_sec + 1e-6 * (double)(t).tv_usec)
    lua_createtable(L, 0, 4);
    lua_pushnumber(L, (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec);
    lua_setfield(L, -2, "wall");
    lua_pushnumber(L, SECONDS(ru.ru_utime) + SECONDS(ru.ru_stime));
    lua_setfield(L, -2, "cpu");
    lua_pushnumber(L, SECONDS(kids.ru_utime) + SECONDS(kids.ru_stime));
    lua_setfield(L, -2, "cpu_children");
#undef SECONDS
    lua_pushnumber(L, 1024.0 * (double)ru.ru_maxrss);
    lua_setfield(L, -2, "maxrss");
    return 1;
}

/* ttail.listdir(DIR): the names in a directory, hidden ones left out (an
 * empty list when it cannot be read), for the case names of the REPL. */
static int l_listdir(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    DIR **d = lua_newuserdatauv(L, sizeof *d, 0);
    *d = NULL;
    if (luaL_newmetatable(L, "ttail.dir")) {
        lua_pushcfunction(L, dir_close);
        lua_setfield(L, -2, "__gc");
        lua_pushcfunction(L, dir_close);
        lua_setfield(L, -2, "__close");
    }
    lua_setmetatable(L, -2);
    lua_newtable(L);
    *d = opendir(path);
    if (!*d) return 1;
    lua_Integer n = 0;
    struct dirent *e;
    while ((e = readdir(*d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        lua_pushstring(L, e->d_name);
        lua_rawseti(L, -2, ++n);
    }
    closedir(*d);
    *d = NULL;
    return 1;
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
    lua_pushcfunction(L, l_isatty);
    lua_setfield(L, mod, "isatty");
    lua_pushcfunction(L, l_listdir);
    lua_setfield(L, mod, "listdir");
    lua_pushcfunction(L, l_rusage);
    lua_setfield(L, mod, "rusage");
    tt_l_methods_open(L, mod);
    lua_getfield(L, mod, "methods");     /* for the messages of ttail.options */
    lua_setfield(L, LUA_REGISTRYINDEX, "ttail.methods");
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
