/* Lua bindings of the aero area: m:surface, m:boxes, m:steady, m:aic, m:gaf. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lua.h>
#include <lauxlib.h>
#include "lbind.h"
#include "lutil.h"
#include "aero.h"

/* Reads a list of n+1 numbers at field key (NULL when absent). */
static double *opt_fracs(lua_State *L, int idx, const char *key, int *n)
{
    if (lua_getfield(L, idx, key) == LUA_TNIL) { lua_pop(L, 1); return NULL; }
    if (!lua_istable(L, -1)) luaL_error(L, "surface: option '%s' must be a list of numbers", key);
    int m = (int)luaL_len(L, -1);
    if (m < 2) luaL_error(L, "surface: option '%s' needs at least 2 values", key);
    double *f = lua_newuserdatauv(L, (size_t)m * sizeof *f, 0);  /* freed by the GC */
    for (int i = 0; i < m; i++) {
        lua_geti(L, -2, i + 1);
        if (!lua_isnumber(L, -1)) luaL_error(L, "surface: option '%s' must be a list of numbers", key);
        f[i] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    lua_rotate(L, -2, 1);   /* keep the buffer anchored below the list */
    lua_pop(L, 1);
    *n = m - 1;
    return f;
}

static void spacing(lua_State *L, int idx, const char *key, int n, double **f)
{
    const char *sp = tt_l_optstr(L, idx, "surface", key, "uniform");
    if (strcmp(sp, "uniform") == 0) return;
    if (strcmp(sp, "cosine") != 0)
        luaL_error(L, "surface: option '%s' must be \"uniform\" or \"cosine\" (got \"%s\")", key, sp);
    if (*f) luaL_error(L, "surface: option '%s' conflicts with explicit fractions", key);
    double *r = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *r, 0);
    for (int i = 0; i <= n; i++) r[i] = 0.5 * (1 - cos(M_PI * i / n));
    r[0] = 0; r[n] = 1;
    *f = r;
}

static void read_le(lua_State *L, int idx, tt_surface *s)
{
    if (lua_getfield(L, idx, "le") != LUA_TTABLE || luaL_len(L, -1) != 2)
        luaL_error(L, "surface '%s': option 'le' must be {{x,y,z},{x,y,z}}", s->name);
    for (int k = 0; k < 2; k++) {
        if (lua_geti(L, -1, k + 1) != LUA_TTABLE || luaL_len(L, -1) != 3)
            luaL_error(L, "surface '%s': option 'le' must be {{x,y,z},{x,y,z}}", s->name);
        for (int d = 0; d < 3; d++) {
            lua_geti(L, -1, d + 1);
            if (!lua_isnumber(L, -1))
                luaL_error(L, "surface '%s': option 'le' must be {{x,y,z},{x,y,z}}", s->name);
            s->le[k][d] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
}

static int l_surface(lua_State *L)
{
    static const char *const known[] = { "le", "chord", "nspan", "nchord", "structure", "pivot",
        "span_spacing", "chord_spacing", "span_frac", "chord_frac", NULL };
    tt_model *m = tt_l_checkmodel(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    tt_l_checkopts(L, 2, "surface", known, 1);
    tt_surface s;
    memset(&s, 0, sizeof s);
    if (lua_geti(L, 2, 1) != LUA_TSTRING) luaL_error(L, "surface: the first entry must be the name");
    size_t len;
    const char *name = lua_tolstring(L, -1, &len);
    if (len == 0 || len >= sizeof s.name) luaL_error(L, "surface: name must have 1 to %d characters",
                                                    (int)sizeof s.name - 1);
    memcpy(s.name, name, len + 1);
    lua_pop(L, 1);
    read_le(L, 2, &s);
    if (lua_getfield(L, 2, "chord") != LUA_TTABLE || luaL_len(L, -1) != 2)
        luaL_error(L, "surface '%s': option 'chord' must be {c1, c2}", s.name);
    for (int k = 0; k < 2; k++) {
        lua_geti(L, -1, k + 1);
        if (!lua_isnumber(L, -1)) luaL_error(L, "surface '%s': option 'chord' must be {c1, c2}", s.name);
        s.chord[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    int nsf = -1, ncf = -1;
    double *sf = opt_fracs(L, 2, "span_frac", &nsf);
    double *cf = opt_fracs(L, 2, "chord_frac", &ncf);
    s.nspan = tt_l_optint(L, 2, "surface", "nspan", sf ? nsf : -1);
    s.nchord = tt_l_optint(L, 2, "surface", "nchord", cf ? ncf : -1);
    if (s.nspan == -1 && !sf) luaL_error(L, "surface '%s': option 'nspan' is required", s.name);
    if (s.nchord == -1 && !cf) luaL_error(L, "surface '%s': option 'nchord' is required", s.name);
    if (s.nspan < 1) luaL_error(L, "surface '%s': nspan must be >= 1 (got %d)", s.name, s.nspan);
    if (s.nchord < 1) luaL_error(L, "surface '%s': nchord must be >= 1 (got %d)", s.name, s.nchord);
    if (sf && nsf != s.nspan)
        luaL_error(L, "surface '%s': span_frac needs nspan+1 = %d values", s.name, s.nspan + 1);
    if (cf && ncf != s.nchord)
        luaL_error(L, "surface '%s': chord_frac needs nchord+1 = %d values", s.name, s.nchord + 1);
    spacing(L, 2, "span_spacing", s.nspan, &sf);
    spacing(L, 2, "chord_spacing", s.nchord, &cf);
    s.span_frac = sf;
    s.chord_frac = cf;
    const char *st = tt_l_optstr(L, 2, "surface", "structure", NULL);
    if (st) {
        if (strlen(st) >= sizeof s.structure)
            luaL_error(L, "surface '%s': structure name too long", s.name);
        strcpy(s.structure, st);
    }
    s.has_pivot = tt_l_optvec3(L, 2, "surface", "pivot", s.pivot);
    tt_err err = { 0 };
    if (tt_aero_add_surface(m->aero, &s, &err)) return tt_l_fail(L, &err);
    tt_model_touch(m);
    return 0;
}

/* Shared analysis options: mach, floor, scheme, sym, incidence, aoa. The
 * incidence array lives in a userdata left on the stack. */
static void read_aero_opts(lua_State *L, int idx, const char *func, const tt_model *m,
                           tt_aero_opts *o)
{
    memset(o, 0, sizeof *o);
    o->mach = tt_l_optnum(L, idx, func, "mach", 0);
    if (!(o->mach >= 0 && o->mach < 1))
        luaL_error(L, "%s: option 'mach' must be in [0, 1): subsonic only (got %g)", func, o->mach);
    o->floor = tt_l_optbool(L, idx, func, "floor", tt_l_session_bool(L, "floor", 0));
    const char *sch = tt_l_optstr(L, idx, func, "scheme", "parabolic");
    if (strcmp(sch, "quartic") == 0) o->quartic = 1;
    else if (strcmp(sch, "parabolic") != 0)
        luaL_error(L, "%s: option 'scheme' must be \"parabolic\" or \"quartic\" (got \"%s\")", func, sch);
    const char *sym = tt_l_optstr(L, idx, func, "sym", "none");
    if (strcmp(sym, "symmetric") == 0) o->ysym = 1;
    else if (strcmp(sym, "antisymmetric") == 0) o->ysym = -1;
    else if (strcmp(sym, "none") != 0)
        luaL_error(L, "%s: option 'sym' must be \"none\", \"symmetric\" or \"antisymmetric\"", func);
    o->aoa = tt_l_optnum(L, idx, func, "aoa", 0);
    int ns = tt_aero_nsurfaces(m->aero);
    double *inc = lua_newuserdatauv(L, (size_t)(ns > 0 ? ns : 1) * sizeof *inc, 0);
    for (int i = 0; i < ns; i++) inc[i] = 0;
    o->incidence = inc;
    o->nincidence = ns;
    int t = lua_getfield(L, idx, "incidence");
    if (t == LUA_TNUMBER) {
        double v = lua_tonumber(L, -1);
        for (int i = 0; i < ns; i++)
            if (tt_aero_surface(m->aero, i)->has_pivot) inc[i] = v;
    } else if (t == LUA_TTABLE) {
        lua_pushnil(L);
        while (lua_next(L, -2)) {
            const char *k = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : NULL;
            int i = k ? tt_aero_find(m->aero, k) : -1;
            if (i < 0) luaL_error(L, "%s: incidence: unknown surface '%s'", func, k ? k : "?");
            if (!lua_isnumber(L, -1)) luaL_error(L, "%s: incidence of '%s' must be a number", func, k);
            if (!tt_aero_surface(m->aero, i)->has_pivot)
                luaL_error(L, "%s: incidence: surface '%s' has no pivot", func, k);
            inc[i] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
    } else if (t != LUA_TNIL) {
        luaL_error(L, "%s: option 'incidence' must be a number or a table {SURFACE = deg}", func);
    }
    lua_pop(L, 1);
}

static void push_box(lua_State *L, const tt_boxes *b, const tt_aero *a, int j)
{
    lua_createtable(L, 0, 12);
    lua_createtable(L, 4, 0);
    for (int c = 0; c < 4; c++) {
        tt_l_pushvec3(L, b->corner[j][c]);
        lua_rawseti(L, -2, c + 1);
    }
    lua_setfield(L, -2, "corners");
    tt_l_pushvec3(L, b->normal[j]); lua_setfield(L, -2, "normal");
    tt_l_pushvec3(L, b->ctrl[j]); lua_setfield(L, -2, "control");
    tt_l_pushvec3(L, b->load[j]); lua_setfield(L, -2, "load");
    tt_l_pushvec3(L, b->mid[j]); lua_setfield(L, -2, "mid");
    tt_l_pushvec3(L, b->P1[j]); lua_setfield(L, -2, "P1");
    tt_l_pushvec3(L, b->P3[j]); lua_setfield(L, -2, "P3");
    lua_pushnumber(L, b->area[j]); lua_setfield(L, -2, "area");
    lua_pushnumber(L, b->dx[j]); lua_setfield(L, -2, "chord");
    if (b->nsurf > 0) {
        lua_pushstring(L, tt_aero_surface(a, b->surf[j])->name); lua_setfield(L, -2, "surface");
        lua_pushinteger(L, b->strip[j] + 1); lua_setfield(L, -2, "strip");
        lua_pushinteger(L, b->row[j] + 1); lua_setfield(L, -2, "row");
    }
}

static int l_boxes(lua_State *L)
{
    static const char *const known[] = { "incidence", "aoa", NULL };
    tt_model *m = tt_l_checkmodel(L, 1);
    tt_aero_opts o;
    memset(&o, 0, sizeof o);
    if (!lua_isnoneornil(L, 2)) {
        tt_l_checkopts(L, 2, "boxes", known, 0);
        read_aero_opts(L, 2, "boxes", m, &o);
    }
    tt_boxes *b;
    tt_err err = { 0 };
    if (tt_aero_nboxes(m->aero) == 0) { lua_newtable(L); return 1; }
    if (tt_aero_boxes(m->aero, &o, &b, &err)) return tt_l_fail(L, &err);
    lua_createtable(L, b->n, 0);
    for (int j = 0; j < b->n; j++) {
        push_box(L, b, m->aero, j);
        lua_rawseti(L, -2, j + 1);
    }
    tt_boxes_free(b);
    return 1;
}

void tt_l_aero_methods(lua_State *L)
{
    static const luaL_Reg methods[] = {
        { "surface", l_surface }, { "boxes", l_boxes },
        { NULL, NULL } };
    luaL_setfuncs(L, methods, 0);
}
