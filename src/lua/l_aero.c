/* Lua bindings of the aero area: m:surface, m:boxes, m:steady, m:aic, m:gaf. */
#include <math.h>
#include <time.h>
#include <stdlib.h>
#include <string.h>
#include <lua.h>
#include <lauxlib.h>
#include "lbind.h"
#include "lutil.h"
#include "core/qtab.h"
#include "aero/aero.h"
#include "structure/structure.h"

/* Reads a list of n+1 numbers at field key (NULL when absent). */
static double *opt_fracs(lua_State *L, int idx, const char *key, int *n)
{
    if (lua_getfield(L, idx, key) == LUA_TNIL) { lua_pop(L, 1); return NULL; }
    if (!lua_istable(L, -1)) luaL_error(L, "m:surface: option '%s' must be a list of numbers", key);
    int m = (int)luaL_len(L, -1);
    if (m < 2) luaL_error(L, "m:surface: option '%s' needs at least 2 values", key);
    double *f = lua_newuserdatauv(L, (size_t)m * sizeof *f, 0);  /* freed by the GC */
    for (int i = 0; i < m; i++) {
        lua_geti(L, -2, i + 1);
        if (!lua_isnumber(L, -1)) luaL_error(L, "m:surface: option '%s' must be a list of numbers", key);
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
    const char *sp = tt_l_optstr(L, idx, "m:surface", key, "uniform");
    if (strcmp(sp, "uniform") == 0) return;
    if (strcmp(sp, "cosine") != 0)
        luaL_error(L, "m:surface: option '%s' must be \"uniform\" or \"cosine\" (got \"%s\")", key, sp);
    if (*f) luaL_error(L, "m:surface: option '%s' conflicts with explicit fractions", key);
    double *r = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *r, 0);
    for (int i = 0; i <= n; i++) r[i] = 0.5 * (1 - cos(M_PI * i / n));
    r[0] = 0; r[n] = 1;
    *f = r;
}

static void read_le(lua_State *L, int idx, tt_surface *s)
{
    if (lua_getfield(L, idx, "le") != LUA_TTABLE || luaL_len(L, -1) != 2)
        luaL_error(L, "m:surface: surface '%s': option 'le' must be {{x,y,z},{x,y,z}}", s->name);
    for (int k = 0; k < 2; k++) {
        if (lua_geti(L, -1, k + 1) != LUA_TTABLE || luaL_len(L, -1) != 3)
            luaL_error(L, "m:surface: surface '%s': option 'le' must be {{x,y,z},{x,y,z}}", s->name);
        for (int d = 0; d < 3; d++) {
            lua_geti(L, -1, d + 1);
            if (!lua_isnumber(L, -1))
                luaL_error(L, "m:surface: surface '%s': option 'le' must be {{x,y,z},{x,y,z}}", s->name);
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
    tt_l_checkopts(L, 2, "m:surface", known, 1);
    tt_surface s;
    memset(&s, 0, sizeof s);
    if (lua_geti(L, 2, 1) != LUA_TSTRING) luaL_error(L, "m:surface: the first entry must be the name");
    size_t len;
    const char *name = lua_tolstring(L, -1, &len);
    if (len == 0 || len >= sizeof s.name) luaL_error(L, "m:surface: name must have 1 to %d characters",
                                                    (int)sizeof s.name - 1);
    memcpy(s.name, name, len + 1);
    lua_pop(L, 1);
    read_le(L, 2, &s);
    if (lua_getfield(L, 2, "chord") != LUA_TTABLE || luaL_len(L, -1) != 2)
        luaL_error(L, "m:surface: surface '%s': option 'chord' must be {c1, c2}", s.name);
    for (int k = 0; k < 2; k++) {
        lua_geti(L, -1, k + 1);
        if (!lua_isnumber(L, -1)) luaL_error(L, "m:surface: surface '%s': option 'chord' must be {c1, c2}", s.name);
        s.chord[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    int nsf = -1, ncf = -1;
    double *sf = opt_fracs(L, 2, "span_frac", &nsf);
    double *cf = opt_fracs(L, 2, "chord_frac", &ncf);
    s.nspan = tt_l_optint(L, 2, "m:surface", "nspan", sf ? nsf : -1);
    s.nchord = tt_l_optint(L, 2, "m:surface", "nchord", cf ? ncf : -1);
    if (s.nspan == -1 && !sf) luaL_error(L, "m:surface: surface '%s': option 'nspan' is required", s.name);
    if (s.nchord == -1 && !cf) luaL_error(L, "m:surface: surface '%s': option 'nchord' is required", s.name);
    if (s.nspan < 1) luaL_error(L, "m:surface: surface '%s': nspan must be >= 1 (got %d)", s.name, s.nspan);
    if (s.nchord < 1) luaL_error(L, "m:surface: surface '%s': nchord must be >= 1 (got %d)", s.name, s.nchord);
    if (sf && nsf != s.nspan)
        luaL_error(L, "m:surface: surface '%s': span_frac needs nspan+1 = %d values", s.name, s.nspan + 1);
    if (cf && ncf != s.nchord)
        luaL_error(L, "m:surface: surface '%s': chord_frac needs nchord+1 = %d values", s.name, s.nchord + 1);
    spacing(L, 2, "span_spacing", s.nspan, &sf);
    spacing(L, 2, "chord_spacing", s.nchord, &cf);
    s.span_frac = sf;
    s.chord_frac = cf;
    const char *st = tt_l_optstr(L, 2, "m:surface", "structure", NULL);
    if (st) {
        if (strlen(st) >= sizeof s.structure)
            luaL_error(L, "m:surface: surface '%s': structure name too long", s.name);
        strcpy(s.structure, st);
    }
    s.has_pivot = tt_l_optvec3(L, 2, "m:surface", "pivot", s.pivot);
    tt_err err = { 0 };
    if (tt_aero_add_surface(m->aero, &s, &err)) return tt_l_fail(L, "m:surface", &err);
    tt_model_touch(m);
    return 0;
}

/* incidence = deg (every surface with a pivot) | {SURFACE = deg}: one value
 * per surface, in a userdata left on the stack to own the array. */
double *tt_l_incidence(lua_State *L, int idx, const char *func, const tt_model *m)
{
    int ns = tt_aero_nsurfaces(m->aero);
    double *inc = lua_newuserdatauv(L, (size_t)(ns > 0 ? ns : 1) * sizeof *inc, 0);
    for (int i = 0; i < ns; i++) inc[i] = 0;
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
    return inc;
}

/* Shared analysis options: mach, floor, scheme, sym, incidence, aoa. The
 * incidence array lives in a userdata left on the stack. */
void tt_l_aero_opts(lua_State *L, int idx, const char *func, const tt_model *m, tt_aero_opts *o)
{
    memset(o, 0, sizeof *o);
    o->mach = tt_l_optnum(L, idx, func, "mach", 0);
    if (!(o->mach >= 0 && o->mach < 1))
        luaL_error(L, "%s: option 'mach' must be in [0, 1): subsonic only (got %f)", func, o->mach);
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
    o->incidence = tt_l_incidence(L, idx, func, m);
    o->nincidence = tt_aero_nsurfaces(m->aero);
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
        tt_l_checkopts(L, 2, "m:boxes", known, 0);
        tt_l_aero_opts(L, 2, "m:boxes", m, &o);
    }
    tt_boxes *b;
    tt_err err = { 0 };
    if (tt_aero_nboxes(m->aero) == 0) { lua_newtable(L); return 1; }
    if (tt_aero_boxes(m->aero, &o, &b, &err)) return tt_l_fail(L, "m:boxes", &err);
    lua_createtable(L, b->n, 0);
    for (int j = 0; j < b->n; j++) {
        push_box(L, b, m->aero, j);
        lua_rawseti(L, -2, j + 1);
    }
    tt_boxes_free(b);
    return 1;
}

/* Spanwise lift distribution of surface i: per strip lift, lift per unit
 * span, cl. */
static void push_strips(lua_State *L, const tt_steady *st, const tt_surface *s, int i)
{
    const tt_boxes *b = st->boxes;
    lua_createtable(L, s->nspan, 0);
    for (int k = 0; k < s->nspan; k++) {
        double lift = 0, area = 0, pos[3] = { 0, 0, 0 };
        int j0 = b->first[i] + k * s->nchord;
        for (int j = j0; j < j0 + s->nchord; j++) {
            for (int d = 0; d < 3; d++) lift += st->force[j][d] * st->liftdir[i][d];
            area += b->area[j];
        }
        for (int d = 0; d < 3; d++)
            pos[d] = 0.5 * (b->P1[j0][d] + b->P3[j0][d]);
        double dy = b->P3[j0][1] - b->P1[j0][1], dz = b->P3[j0][2] - b->P1[j0][2];
        double width = sqrt(dy * dy + dz * dz);
        lua_createtable(L, 0, 6);
        tt_l_pushvec3(L, pos); lua_setfield(L, -2, "pos");
        lua_pushnumber(L, 0.5 * (s->span_frac[k] + s->span_frac[k + 1]));
        lua_setfield(L, -2, "eta");
        lua_pushnumber(L, width); lua_setfield(L, -2, "width");
        lua_pushnumber(L, lift); lua_setfield(L, -2, "lift");
        lua_pushnumber(L, lift / width); lua_setfield(L, -2, "lift_per_span");
        lua_pushnumber(L, lift / (st->q * area)); lua_setfield(L, -2, "cl");
        lua_rawseti(L, -2, k + 1);
    }
}

static int l_steady(lua_State *L)
{
    static const char *const known[] = { "V", "rho", "mach", "incidence", "aoa", "floor", "sym",
        NULL };
    tt_model *m = tt_l_checkmodel(L, 1);
    if (lua_isnoneornil(L, 2)) lua_newtable(L);
    luaL_checktype(L, 2, LUA_TTABLE);
    tt_l_checkopts(L, 2, "m:steady", known, 0);
    tt_aero_opts o;
    tt_l_aero_opts(L, 2, "m:steady", m, &o);
    double V = tt_l_optnum(L, 2, "m:steady", "V", 1);
    double rho = tt_l_optnum(L, 2, "m:steady", "rho", 1.225);
    if (!(V > 0)) luaL_error(L, "m:steady: option 'V' must be positive (got %f)", V);
    if (!(rho > 0)) luaL_error(L, "m:steady: option 'rho' must be positive (got %f)", rho);
    tt_steady *st;
    tt_err err = { 0 };
    if (tt_vlm_steady(m->aero, &o, V, rho, &st, &err)) return tt_l_fail(L, "m:steady", &err);
    const tt_boxes *b = st->boxes;
    lua_createtable(L, 0, 12);
    lua_pushnumber(L, st->q); lua_setfield(L, -2, "q");
    lua_pushnumber(L, V); lua_setfield(L, -2, "V");
    lua_pushnumber(L, rho); lua_setfield(L, -2, "rho");
    const char *tabs[] = { "CL", "lift", "area", "force", "moment", "strips" };
    for (int t = 0; t < 6; t++) {
        lua_createtable(L, 0, st->nsurf);
        for (int i = 0; i < st->nsurf; i++) {
            const tt_surface *s = tt_aero_surface(m->aero, i);
            switch (t) {
            case 0: lua_pushnumber(L, st->CL[i]); break;
            case 1: lua_pushnumber(L, st->lift[i]); break;
            case 2: lua_pushnumber(L, st->sarea[i]); break;
            case 3: tt_l_pushvec3(L, st->sforce[i]); break;
            case 4: tt_l_pushvec3(L, st->smoment[i]); break;
            default: push_strips(L, st, s, i);
            }
            lua_setfield(L, -2, s->name);
        }
        lua_setfield(L, -2, tabs[t]);
    }
    lua_createtable(L, b->n, 0);
    lua_createtable(L, b->n, 0);
    for (int j = 0; j < b->n; j++) {
        lua_pushnumber(L, st->dcp[j]);
        lua_rawseti(L, -3, j + 1);
        lua_createtable(L, 0, 5);
        lua_pushstring(L, tt_aero_surface(m->aero, b->surf[j])->name); lua_setfield(L, -2, "surface");
        tt_l_pushvec3(L, b->load[j]); lua_setfield(L, -2, "point");
        tt_l_pushvec3(L, st->force[j]); lua_setfield(L, -2, "force");
        lua_pushnumber(L, st->dcp[j]); lua_setfield(L, -2, "dcp");
        lua_pushnumber(L, st->gamma[j]); lua_setfield(L, -2, "gamma");
        lua_rawseti(L, -2, j + 1);
    }
    lua_setfield(L, -3, "boxloads");
    lua_setfield(L, -2, "dcp");
    tt_steady_free(st);
    /* methods and printing: lua/ttail/aero.lua */
    tt_l_require(L, "ttail.aero");
    lua_getfield(L, -1, "steady");
    lua_pushvalue(L, -3);
    lua_call(L, 1, 1);
    return 1;
}

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int l_aic(lua_State *L)
{
    static const char *const known[] = { "k", "mach", "floor", "scheme", "sym", "incidence", "aoa",
        "matrix", NULL };
    tt_model *m = tt_l_checkmodel(L, 1);
    if (lua_isnoneornil(L, 2)) lua_newtable(L);
    luaL_checktype(L, 2, LUA_TTABLE);
    tt_l_checkopts(L, 2, "m:aic", known, 0);
    /* matrix = "A": the influence matrix itself (w/U = A dcp), not inverted */
    const char *which = tt_l_optstr(L, 2, "m:aic", "matrix", "Q");
    if (strcmp(which, "Q") != 0 && strcmp(which, "A") != 0)
        luaL_error(L, "m:aic: option 'matrix' must be \"Q\" or \"A\" (got \"%s\")", which);
    tt_aero_opts o;
    tt_l_aero_opts(L, 2, "m:aic", m, &o);
    double k = tt_l_optnum(L, 2, "m:aic", "k", 0);
    if (!(k >= 0)) luaL_error(L, "m:aic: option 'k' must be >= 0 (got %f)", k);
    tt_boxes *b;
    tt_cmat *Q;
    tt_err err = { 0 };
    if (tt_aero_boxes(m->aero, &o, &b, &err)) return tt_l_fail(L, "m:aic", &err);
    int n = b->n;
    Q = tt_cmat_alloc(n, n);
    if (!Q) { tt_boxes_free(b); return luaL_error(L, "m:aic: out of memory"); }
    double t0 = wall(), t1, t2;
    int rc = tt_dlm_ajj(b, k / m->bref, &o, Q, &err);
    tt_boxes_free(b);
    t1 = wall();
    if (!rc && which[0] == 'Q') rc = tt_dlm_qjj_from_ajj(Q, &err);
    t2 = wall();
    if (rc) { tt_cmat_free(Q); return tt_l_fail(L, "m:aic", &err); }
    tt_l_pushcmatrix(L, Q);
    /* second result: wall-clock timings, for benchmarks */
    lua_createtable(L, 0, 3);
    lua_pushinteger(L, n); lua_setfield(L, -2, "boxes");
    lua_pushnumber(L, t1 - t0); lua_setfield(L, -2, "assembly");
    lua_pushnumber(L, t2 - t1); lua_setfield(L, -2, "inversion");
    return 2;
}

/* ---- GAFs ------------------------------------------------------------------ */

#define TT_GAFTABLE_MT "ttail.gaftable"

typedef struct { tt_qtab *t; } gaftable_ud;

static gaftable_ud *checkgaftable(lua_State *L, int idx)
{
    gaftable_ud *u = luaL_checkudata(L, idx, TT_GAFTABLE_MT);
    if (!u->t) luaL_argerror(L, idx, "GAF table is closed");
    return u;
}

static int gaftable_gc(lua_State *L)
{
    gaftable_ud *u = luaL_checkudata(L, 1, TT_GAFTABLE_MT);
    tt_qtab_free(u->t);
    u->t = NULL;
    return 0;
}

static int gaftable_tostring(lua_State *L)
{
    gaftable_ud *u = luaL_checkudata(L, 1, TT_GAFTABLE_MT);
    if (!u->t) { lua_pushliteral(L, "ttail.gaftable (closed)"); return 1; }
    lua_pushfstring(L, "ttail.gaftable (%d modes, %d values of k from %f to %f)",
                    u->t->n, u->t->nk, u->t->k[0], u->t->k[u->t->nk - 1]);
    return 1;
}

/* T:eval(k) or T(k): the interpolated n x n cmatrix. */
static int gaftable_eval(lua_State *L)
{
    gaftable_ud *u = checkgaftable(L, 1);
    double k = luaL_checknumber(L, 2);
    if (!(k >= 0)) luaL_error(L, "gaftable: k must be >= 0 (got %f)", k);
    tt_cmat *Q = tt_cmat_alloc(u->t->n, u->t->n);
    if (!Q) return luaL_error(L, "gaftable: out of memory");
    tt_qtab_eval(u->t, k, Q, NULL);
    tt_l_pushcmatrix(L, Q);
    return 1;
}

static int gaftable_k(lua_State *L)
{
    gaftable_ud *u = checkgaftable(L, 1);
    lua_createtable(L, u->t->nk, 0);
    for (int i = 0; i < u->t->nk; i++) {
        lua_pushnumber(L, u->t->k[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

static int gaftable_size(lua_State *L)
{
    lua_pushinteger(L, checkgaftable(L, 1)->t->n);
    return 1;
}

static void gaftable_class(lua_State *L)
{
    static const luaL_Reg meta[] = { { "__gc", gaftable_gc }, { "__close", gaftable_gc },
        { "__tostring", gaftable_tostring }, { "__call", gaftable_eval }, { NULL, NULL } };
    static const luaL_Reg methods[] = { { "eval", gaftable_eval }, { "kvalues", gaftable_k },
        { "size", gaftable_size }, { NULL, NULL } };
    if (luaL_getmetatable(L, TT_GAFTABLE_MT) != LUA_TNIL) { lua_pop(L, 1); return; }
    lua_pop(L, 1);
    tt_l_newclass(L, TT_GAFTABLE_MT, meta, methods);
    lua_pop(L, 1);
}

/* k = number | {k1, ...}: reduced frequencies >= 0 in a userdata left on
 * the stack; *single tells a number from a list. */
int tt_l_gaf_klist(lua_State *L, int idx, const char *func, double **out, int *single)
{
    int nk, t = lua_getfield(L, idx, "k");
    *single = 0;
    if (t == LUA_TNUMBER) { *single = 1; nk = 1; }
    else if (t == LUA_TTABLE) nk = (int)luaL_len(L, -1);
    else return luaL_error(L, "%s: option 'k' (reduced frequency) must be a number or a list of numbers", func);
    if (nk < 1) luaL_error(L, "%s: option 'k' is an empty list", func);
    int kidx = lua_gettop(L);
    double *k = lua_newuserdatauv(L, (size_t)nk * sizeof *k, 0);
    for (int i = 0; i < nk; i++) {
        if (*single) k[i] = lua_tonumber(L, kidx);
        else {
            lua_geti(L, kidx, i + 1);
            if (!lua_isnumber(L, -1)) luaL_error(L, "%s: option 'k': entry %d is not a number", func, i + 1);
            k[i] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        if (!(k[i] >= 0)) luaL_error(L, "%s: option 'k' must be >= 0 (got %f)", func, k[i]);
    }
    lua_remove(L, kidx);
    *out = k;
    return nk;
}

/* One cmatrix for a single k, else a list; the userdata take ownership. */
int tt_l_gaf_push(lua_State *L, tt_cmat **Q, int nk, int single)
{
    if (single) { tt_l_pushcmatrix(L, Q[0]); return 1; }
    lua_createtable(L, nk, 0);
    for (int i = 0; i < nk; i++) {
        tt_l_pushcmatrix(L, Q[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

/* m:gaf{method = "dlm"}: the standard doublet lattice, one cmatrix per k
 * or, with interp, a gaftable. */
int tt_l_gaf_dlm(lua_State *L)
{
    const char *func = "m:gaf";
    static const char *const known[] = { "method", "k", "nmodes", "mach", "floor", "scheme", "sym",
        "incidence", "aoa", "interp", NULL };
    tt_model *m = tt_l_checkmodel(L, 1);
    tt_l_checkopts(L, 2, func, known, 0);
    tt_aero_opts o;
    tt_l_aero_opts(L, 2, func, m, &o);
    int nmodes = tt_l_optint(L, 2, func, "nmodes", -1);
    if (nmodes == -1) luaL_error(L, "%s: option 'nmodes' is required", func);
    if (nmodes < 1) luaL_error(L, "%s: option 'nmodes' must be >= 1 (got %d)", func, nmodes);
    const char *interp = tt_l_optstr(L, 2, func, "interp", NULL);
    int itype = -1;
    if (interp) {
        if (strcmp(interp, "linear") == 0) itype = TT_QTAB_LINEAR;
        else if (strcmp(interp, "spline") == 0) itype = TT_QTAB_SPLINE;
        else luaL_error(L, "%s: option 'interp' must be \"linear\" or \"spline\" (got \"%s\")", func, interp);
    }
    int single;
    double *k;
    int nk = tt_l_gaf_klist(L, 2, func, &k, &single);
    tt_cmat **Q = lua_newuserdatauv(L, (size_t)nk * sizeof *Q, 0);
    tt_err err = { 0 };
    if (tt_aero_nboxes(m->aero) == 0) luaL_error(L, "%s: the model has no lifting surfaces", func);
    if (tt_aero_resolve(m->aero, m->st, &err)) return tt_l_fail(L, func, &err);
    tt_modes *md = NULL;
    if (tt_modes_compute(m->st, nmodes, &md, &err)) return tt_l_fail(L, func, &err);
    int rc = tt_aero_gaf(m, md, nmodes, k, nk, &o, Q, &err);
    tt_modes_free(md);
    if (rc) return tt_l_fail(L, func, &err);
    if (itype < 0) return tt_l_gaf_push(L, Q, nk, single);
    gaftable_class(L);
    gaftable_ud *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->t = NULL;
    luaL_setmetatable(L, TT_GAFTABLE_MT);
    u->t = tt_qtab_alloc(nmodes, nk, k, Q, itype, &err);
    for (int i = 0; i < nk; i++) tt_cmat_free(Q[i]);
    if (!u->t) return tt_l_fail(L, func, &err);
    return 1;
}

/* m:gaf{method = ...}: the method's function, called from C. */
static int l_gaf(lua_State *L)
{
    tt_l_checkmodel(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    lua_settop(L, 2);
    const char *name = tt_l_optstr(L, 2, "m:gaf", "method", "dlm");
    const tt_l_method *mt = tt_l_method_find(name);
    if (!mt) return tt_l_method_unknown(L, "m:gaf", name);
    return mt->gaf(L);
}

void tt_l_aero_methods(lua_State *L)
{
    static const luaL_Reg methods[] = {
        { "surface", l_surface }, { "boxes", l_boxes }, { "steady", l_steady }, { "aic", l_aic },
        { "gaf", l_gaf },
        { NULL, NULL } };
    luaL_setfuncs(L, methods, 0);
}
