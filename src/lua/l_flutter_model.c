/* m:flutter: flutter of a ttail model. "dlm": mass-normalised modes of the
 * structure (M = I, K = diag(omega^2)) and doublet-lattice GAFs tabulated
 * at the reduced frequencies kref, then the solvers of flutter.c; "aim"
 * and "csir" the same with the T-tail terms of tterms.h added to the GAFs.
 * "uvlm" is dispatched to the UVLM binding's _flutter_uvlm model method. */
#include <stdio.h>
#include <string.h>
#include <lua.h>
#include <lauxlib.h>
#include "lbind.h"
#include "lutil.h"
#include "core/model.h"
#include "structure/structure.h"
#include "aero/aero.h"
#include "flutter/flutter.h"
#include "l_flutter.h"
#include "tterms/tterms.h"

#define MODES_MT "ttail.flutter.modes"

/* Reduced frequencies of the GAF table: dense where T-tail and wing
 * flutter lives (k of a few hundredths to a few tenths), k = 0 for
 * divergence. */
static const double dlm_default_k[] = { 0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3,
                                        0.5, 1.0 };
#define DLM_DEFAULT_NMODES 6

static int modes_gc(lua_State *L)
{
    tt_modes **md = luaL_checkudata(L, 1, MODES_MT);
    tt_modes_free(*md);
    *md = NULL;
    return 0;
}

static tt_modes **new_modes_slot(lua_State *L)
{
    tt_modes **md = lua_newuserdatauv(L, sizeof *md, 0);
    *md = NULL;
    if (luaL_newmetatable(L, MODES_MT)) {
        lua_pushcfunction(L, modes_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    return md;
}


/* tmethod: 0 for the standard DLM, else TT_TTERMS_AIM / TT_TTERMS_CSIR. */
static int flutter_dlm(lua_State *L, tt_model *m, int tmethod)
{
    const char *func = "m:flutter";
    static const char *const known[] = { "method", "solver", "V", "rho", "altitude", "mach",
        "nmodes", "damping", "damping_as", "floor", "quadratic", "chordwise", "incidence", "aoa",
        "kref", "interp", "nk", "vtol", "progress", "scheme", "sym", "cv", NULL };
    tt_l_checkopts(L, 2, func, known, 0);
    lua_getfield(L, 2, "cv");
    if (!lua_isnil(L, -1) && tmethod != TT_TTERMS_AIM)
        luaL_error(L, "%s: option 'cv' applies to method \"aim\" only", func);
    lua_pop(L, 1);
    tt_tterms_opts tto;
    tt_tterms_opts_init(&tto);
    tto.method = tmethod;
    tto.cv = tt_l_optnum(L, 2, func, "cv", tto.cv);
    tt_flutter_opts o;
    tt_flutter_opts_init(&o);
    const char *sname = tt_l_optstr(L, 2, func, "solver", tt_l_session_str(L, "solver", "pk"));
    if (!strcmp(sname, "eig")) sname = "pk";    /* the session default of "uvlm" */
    if ((o.solver = tt_flutter_solver_from_name(sname)) < 0)
        luaL_error(L, "%s: option 'solver' must be \"pk\", \"pkb\", \"k\", \"ke\" or \"g\" (got \"%s\")", func, sname);
    int ksw = tt_flutter_solver_is_ksweep(o.solver);
    double *V;
    int nV = tt_l_flutter_list(L, 2, func, "V", &V);
    if (nV < 0 && !ksw) luaL_error(L, "%s: option 'V' is required", func);
    if (nV == 0) luaL_error(L, "%s: option 'V': empty speed list", func);
    if (nV > 0) {
        for (int i = 0; i < nV; i++)
            if (!(V[i] > 0)) tt_l_flutter_error(L, "%s: option 'V': speed %g must be positive", func, V[i]);
        o.nV = tt_l_flutter_sortspeeds(V, nV);
        o.V = V;
    }
    double rho = tt_l_flutter_density(L, 2, func, -1);
    int nmodes = tt_l_optint(L, 2, func, "nmodes", DLM_DEFAULT_NMODES);
    if (nmodes < 1) luaL_error(L, "%s: option 'nmodes' must be at least 1 (got %d)", func, nmodes);
    double *kref;
    int nk = tt_l_flutter_list(L, 2, func, "kref", &kref);
    if (nk == 0) luaL_error(L, "%s: option 'kref': empty list", func);
    if (nk < 0) { kref = (double *)dlm_default_k; nk = sizeof dlm_default_k / sizeof dlm_default_k[0]; }
    for (int i = 0; i < nk; i++)
        if (!(kref[i] >= 0)) tt_l_flutter_error(L, "%s: option 'kref': k = %g must be >= 0", func, kref[i]);
    const char *interp = tt_l_optstr(L, 2, func, "interp", "linear");
    if (strcmp(interp, "linear") && strcmp(interp, "spline"))
        luaL_error(L, "%s: option 'interp' must be \"linear\" or \"spline\" (got \"%s\")", func, interp);
    o.nksweep = tt_l_optint(L, 2, func, "nk", o.nksweep);
    if (o.nksweep < 2) luaL_error(L, "%s: option 'nk' must be at least 2", func);
    o.vtol = tt_l_optnum(L, 2, func, "vtol", o.vtol);
    if (!(o.vtol > 0 && o.vtol < 0.1)) luaL_error(L, "%s: option 'vtol' must be in (0, 0.1)", func);
    int prog = tt_l_optbool(L, 2, func, "progress", 1);
    int quad = tt_l_optbool(L, 2, func, "quadratic", tt_l_session_bool(L, "quadratic", 1));
    int chord = tt_l_optbool(L, 2, func, "chordwise", tt_l_session_bool(L, "chordwise", 1));
    tt_flutter_damping damp;
    tt_l_flutter_damping(L, 2, func, &damp);
    tt_aero_opts ao;
    tt_l_aero_opts(L, 2, func, m, &ao);
    if (tt_aero_nsurfaces(m->aero) < 1) luaL_error(L, "%s: the model has no lifting surfaces", func);

    tt_err err = { 0 };
    int nfree;
    if (tt_reduce_nfree(m->st, &nfree, &err)) luaL_error(L, "%s: %s", func, err.msg);
    if (nmodes > nfree)
        luaL_error(L, "%s: option 'nmodes' = %d is more than the %d modes the structure has "
                   "(its free degrees of freedom)", func, nmodes, nfree);
    tt_modes **md = new_modes_slot(L);
    if (tt_modes_compute(m->st, nmodes, md, &err)) {
        if (err.code == TT_EINVAL || err.code == TT_ENOMEM) luaL_error(L, "%s: %s", func, err.msg);
        return tt_l_fail(L, func, &err);
    }
    if ((*md)->n < nmodes)
        luaL_error(L, "%s: option 'nmodes' = %d is more than the %d modes the structure has", func,
                   nmodes, (*md)->n);
    int n = nmodes;
    tt_mat *M = tt_mat_alloc(n, n), *K = M ? tt_mat_alloc(n, n) : NULL;
    if (!K) { tt_mat_free(M); luaL_error(L, "%s: out of memory", func); }
    tt_l_pushmatrix(L, M);
    tt_l_pushmatrix(L, K);
    for (int i = 0; i < n; i++) {
        double gm = (*md)->genmass ? (*md)->genmass[i] : 1;
        TT_AT(M, i, i) = gm;
        TT_AT(K, i, i) = gm * (*md)->omega[i] * (*md)->omega[i];
    }
    /* the GAFs, straight into a Lua-owned table */
    tt_cmat **Q = lua_newuserdatauv(L, (size_t)nk * sizeof *Q, 0);
    memset(Q, 0, (size_t)nk * sizeof *Q);
    tt_qtab **tab = tt_l_flutter_newtable(L);
    tto.quadratic = quad;
    tto.chordwise = chord;
    if (tmethod && ao.ysym) luaL_error(L, "%s: option 'sym': half models are not supported by method \"%s\"",
                                       func, tmethod == TT_TTERMS_AIM ? "aim" : "csir");
    int rc = tmethod ? tt_tterms_gaf(m, *md, n, kref, nk, &ao, &tto, Q, &err)
                     : tt_aero_gaf(m, *md, n, kref, nk, &ao, Q, &err);
    if (!rc) *tab = tt_qtab_alloc(n, nk, kref, Q, interp[0] == 's', &err);
    for (int i = 0; i < nk; i++) tt_cmat_free(Q[i]);
    if (rc || !*tab) {
        if (err.code == TT_EINVAL || err.code == TT_ENOMEM) luaL_error(L, "%s: %s", func, err.msg);
        return tt_l_fail(L, func, &err);
    }
    double klo = 0, khi = 0;
    for (int i = 0; i < nk; i++) {
        if (kref[i] > 0 && (klo == 0 || kref[i] < klo)) klo = kref[i];
        if (kref[i] > khi) khi = kref[i];
    }
    o.klo = klo;
    o.khi = khi;
    tt_flutter_sys sys = { .n = n, .M = M, .K = K, .bref = m->bref, .rho = rho, .mach = ao.mach,
                           .tab = *tab };
    tt_flutter_result *r;
    int nret = tt_l_flutter_run(L, func, &sys, &o, &damp, prog, &r);
    if (nret) return nret;
    snprintf(r->method, sizeof r->method, "%s",
             tmethod == TT_TTERMS_AIM ? "aim" : tmethod == TT_TTERMS_CSIR ? "csir" : "dlm");
    char mesh[96];
    tt_aero_describe(m->aero, mesh, sizeof mesh);
    snprintf(r->mesh, sizeof r->mesh, "%s; %d modes; Q at %d k (%s)", mesh, n, nk, interp);
    int len = snprintf(r->toggles, sizeof r->toggles, "floor=%s scheme=%s aoa=%g",
                       ao.floor ? "on" : "off", ao.quartic ? "quartic" : "parabolic", ao.aoa);
    for (int i = 0; i < ao.nincidence && len < (int)sizeof r->toggles; i++)
        if (ao.incidence[i] != 0)
            len += snprintf(r->toggles + len, sizeof r->toggles - len, " %s=%gdeg",
                            tt_aero_surface(m->aero, i)->name, ao.incidence[i]);
    /* the terms each reconstruction adds (tterms.h, tterms.c) */
    if (len < (int)sizeof r->toggles && tmethod == TT_TTERMS_AIM)
        len += snprintf(r->toggles + len, sizeof r->toggles - len,
                        " quadratic=%s chordwise=%s cv=%g terms=tilt,qvel,sideslip%s",
                        quad ? "on" : "off", chord ? "on" : "off", tto.cv, quad ? ",quad" : "");
    else if (len < (int)sizeof r->toggles && tmethod == TT_TTERMS_CSIR)
        len += snprintf(r->toggles + len, sizeof r->toggles - len,
                        " quadratic=%s chordwise=%s terms=bc(v0,grad,geom),kj(bound,chord,dv)%s",
                        quad ? "on" : "off", chord ? "on" : "off", quad ? ",quad" : "");
    else if (len < (int)sizeof r->toggles)
        len += snprintf(r->toggles + len, sizeof r->toggles - len, " (quadratic=%s chordwise=%s: no effect on dlm)",
                        quad ? "on" : "off", chord ? "on" : "off");
    if (damp.kind && len < (int)sizeof r->toggles)
        snprintf(r->toggles + len, sizeof r->toggles - len, " damping=%s",
                 damp.structural ? "structural" : "viscous");
    tt_l_pushflutter(L, r);
    return 1;
}

/* Is the UVLM method registered in the model's method table? Pushes it. */
static int uvlm_method(lua_State *L)
{
    int top = lua_gettop(L), found = 0;
    luaL_getmetatable(L, TT_MODEL_MT);
    if (lua_istable(L, -1) && lua_getfield(L, -1, "methods") == LUA_TTABLE
        && lua_getfield(L, -1, "_flutter_uvlm") == LUA_TFUNCTION) {
        lua_replace(L, top + 1);
        found = 1;
    }
    lua_settop(L, top + found);
    return found;
}

static int m_flutter(lua_State *L)
{
    tt_model *m = tt_l_checkmodel(L, 1);
    if (lua_isnoneornil(L, 2)) { lua_settop(L, 1); lua_newtable(L); }
    luaL_checktype(L, 2, LUA_TTABLE);
    lua_settop(L, 2);
    const char *method = tt_l_optstr(L, 2, "m:flutter", "method", tt_l_session_str(L, "method", "dlm"));
    if (!strcmp(method, "dlm")) return flutter_dlm(L, m, 0);
    if (!strcmp(method, "aim")) return flutter_dlm(L, m, TT_TTERMS_AIM);
    if (!strcmp(method, "csir")) return flutter_dlm(L, m, TT_TTERMS_CSIR);
    int top = lua_gettop(L);
    int have_uvlm = uvlm_method(L);
    if (!strcmp(method, "uvlm")) {
        if (!have_uvlm) return luaL_error(L, "m:flutter: method 'uvlm' is not available");
        lua_pushvalue(L, 1);
        lua_pushvalue(L, 2);
        lua_call(L, 2, LUA_MULTRET);
        return lua_gettop(L) - top;
    }
    return luaL_error(L, "m:flutter: unknown method '%s' (available: %s)", method,
                      have_uvlm ? "dlm, uvlm, aim, csir" : "dlm, aim, csir");
}

void tt_l_flutter_model_methods(lua_State *L)
{
    lua_pushcfunction(L, m_flutter);
    lua_setfield(L, -2, "flutter");
}
