/* Coupling of the UVLM to a ttail model: lattice from the model's
 * surfaces, the structure's mass-normalised modes evaluated at every
 * lattice vertex (rigid arms from the beam or node the surface follows),
 * their quadratic components for the follower-force stiffness, and the
 * linear model built from them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/model.h"
#include "uvlm.h"
#include "uvlm_model.h"

void tt_uvlm_model_free(tt_uvlm_model *um)
{
    if (!um) return;
    tt_uvlm_sys_free(um->sys);
    tt_uvlm_modal_free(um->md);
    tt_uvlm_lattice_free(um->lat);
    tt_modes_free(um->modes);
    free(um);
}

double tt_uvlm_model_bytes(const tt_model *m, int nmodes, const tt_uvlm_opts *o, int statespace)
{
    int ns = tt_aero_nsurfaces(m->aero);
    const tt_surface **sp = malloc(sizeof *sp * (size_t)(ns > 0 ? ns : 1));
    if (!sp) return 0;
    for (int i = 0; i < ns; i++) sp[i] = tt_aero_surface(m->aero, i);
    double K, Kw, N;
    tt_uvlm_lattice_size(sp, ns, o, &K, &Kw, &N);
    free(sp);
    /* A0 and its LU (K x K), A0w (K x Kw), the elimination X (K x (2n + Kw)),
     * SY, FgY, FdY (N + 2n rows of Kw) */
    double bytes = 8.0 * (2 * K * K + K * Kw + K * (2.0 * nmodes + Kw) + (N + 2.0 * nmodes) * Kw);
    /* E and A, square in the states gamma, wake, previous gamma and 3n modal */
    double nx = 2 * K + Kw + 3.0 * nmodes;
    if (statespace) bytes += 2 * 8.0 * nx * nx;
    return bytes;
}

int tt_uvlm_model_build(tt_model *m, int nmodes, const double *incidence, const double *damp,
                        const tt_uvlm_opts *o, tt_uvlm_model **out, tt_err *err)
{
    int rc;
    *out = NULL;
    int ns = tt_aero_nsurfaces(m->aero);
    if (ns <= 0) return TT_ERR(err, TT_EINVAL, "the model has no surfaces");
    if (nmodes < 1) return TT_ERR(err, TT_EINVAL, "nmodes must be at least 1 (got %d)", nmodes);
    if ((rc = tt_aero_resolve(m->aero, m->st, err))) return rc;
    tt_uvlm_model *um = calloc(1, sizeof *um);
    const tt_surface **sp = malloc(sizeof *sp * (size_t)ns);
    if (!um || !sp) { free(um); free(sp); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    for (int i = 0; i < ns; i++) sp[i] = tt_aero_surface(m->aero, i);
    if ((rc = tt_uvlm_lattice_build(sp, ns, incidence, o, &um->lat, err))) goto fail;
    if ((rc = tt_modes_compute(m->st, nmodes, &um->modes, err))) goto fail;
    const tt_uvlm_lattice *lat = um->lat;
    int n = um->modes->n, nv = lat->nv;
    int loaded = o->aoa != 0.0;
    for (int i = 0; incidence && i < ns; i++) loaded |= incidence[i] != 0.0;
    um->md = tt_uvlm_modal_alloc(n, nv, o->quadratic && loaded);
    if (!um->md) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto fail; }
    for (int j = 0; j < n; j++) {
        um->md->omega[j] = um->modes->omega[j];
        um->md->damp[j] = damp ? damp[j] : 0.0;
    }
    for (int s = 0; s < lat->nsurf; s++) {
        const tt_uvlm_surf *ls = &lat->s[s];
        tt_attach at = sp[ls->src]->attach;
        int nvs = (ls->M + 1) * (ls->N + 1);
        for (int v = ls->v0; v < ls->v0 + nvs; v++) {
            const double *p = lat->zeta + 3 * v;
            for (int j = 0; j < n; j++) {
                double th[3];
                if ((rc = tt_modes_point(m->st, um->modes, j, at, p, um->md->u + 3 * ((size_t)j * nv + v), th, err)))
                    goto fail;
            }
            if (um->md->psi)
                for (int j = 0; j < n; j++)
                    for (int k = j; k < n; k++) {
                        double *a = um->md->psi + 3 * (((size_t)j * n + k) * nv + v);
                        if ((rc = tt_modes_quadratic(m->st, um->modes, j, k, at, p, a, err))) goto fail;
                        memcpy(um->md->psi + 3 * (((size_t)k * n + j) * nv + v), a, 3 * sizeof(double));
                    }
        }
    }
    if ((rc = tt_uvlm_linearise(um->lat, um->md, o, &um->sys, err))) goto fail;
    free(sp);
    *out = um;
    return TT_OK;
fail:
    free(sp);
    tt_uvlm_model_free(um);
    return rc;
}
