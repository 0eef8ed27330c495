/* Loaded steady state of the lattice: circulation with a wake of constant
 * strength per strip, total velocity field and Kutta-Joukowski forces. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "uvlm_priv.h"

/* A steady circulation below this times the longest chord (at V = 1) is
 * zero: the rounding of an unloaded solve, set to 0 so that an unloaded
 * lattice is recognised as such. */
static const double TT_UVLM_UNLOADED = 1e-12;

/* Trailing-edge ring of global strip t. */
int tt_uvlm_te_ring(const tt_uvlm_lattice *lat, int t)
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].t0 <= t) s++;
    const tt_uvlm_surf *ls = &lat->s[s];
    return ls->r0 + (ls->M - 1) * ls->N + (t - ls->t0);
}

void tt_uvlm_steady_vel(const tt_uvlm_lattice *lat, const double *zeta, const double *gamma,
                        const double p[3], int dst, double u[3])
{
    for (int k = 0; k < 3; k++) u[k] = lat->uinf[k];
    for (int r = 0; r < lat->K; r++) {
        if (gamma[r] == 0.0) continue;
        int c[4];
        double q[4][3], v[3] = {0, 0, 0};
        tt_uvlm_ring_corners(lat, r, c);
        for (int e = 0; e < 4; e++) memcpy(q[e], zeta + 3 * c[e], sizeof q[e]);
        tt_uvlm_ring_vel(q, p, tt_uvlm_pair_core(lat, tt_uvlm_ring_surf(lat, r), dst), lat->floor, v);
        for (int k = 0; k < 3; k++) u[k] += gamma[r] * v[k];
    }
    /* A steady wake of mw equal rings is one polygon: the inner transverse
     * segments cancel. */
    for (int t = 0; t < lat->nstrip; t++) {
        double g = gamma[tt_uvlm_te_ring(lat, t)];
        if (g == 0.0) continue;
        double w0[4][3], wl[4][3], q[6][3], v[3] = {0, 0, 0};
        tt_uvlm_wake_ring(lat, zeta, 0, t, w0);
        tt_uvlm_wake_ring(lat, zeta, lat->mw - 1, t, wl);
        memcpy(q[0], w0[0], sizeof q[0]);
        memcpy(q[1], w0[1], sizeof q[0]);
        memcpy(q[2], w0[2], sizeof q[0]);
        memcpy(q[3], wl[2], sizeof q[0]);
        memcpy(q[4], wl[3], sizeof q[0]);
        memcpy(q[5], w0[3], sizeof q[0]);
        tt_uvlm_polygon_vel((const double (*)[3])q, 6, p,
                            tt_uvlm_pair_core(lat, tt_uvlm_strip_surf(lat, t), dst), lat->floor, v);
        for (int k = 0; k < 3; k++) u[k] += g * v[k];
    }
}

void tt_uvlm_kj_forces(const tt_uvlm_lattice *lat, const double *zeta, const double *gamma,
                       double *fseg, double *f)
{
    /* The trailing edge carries no net circulation in a steady wake: its
     * segments have gs = 0. Each segment's force is computed by one thread
     * and summed at its end vertices in segment order, so the sums do not
     * depend on the thread count. */
#pragma omp parallel for schedule(dynamic, 4)
    for (int e = 0; e < lat->nseg; e++) {
        const tt_uvlm_seg *g = &lat->seg[e];
        double gs = tt_uvlm_seg_gamma(lat, g, gamma), mid[3], l[3], v[3], vl[3];
        double *fx = fseg + 3 * e;
        if (gs == 0.0) {
            fx[0] = fx[1] = fx[2] = 0;
            continue;
        }
        tt_uvlm_seg_geom(g, zeta, mid, l);
        tt_uvlm_steady_vel(lat, zeta, gamma, mid, g->surf, v);
        tt_v3_cross(v, l, vl);
        for (int k = 0; k < 3; k++) fx[k] = g->share * gs * vl[k];
    }
    memset(f, 0, sizeof(double) * 3 * (size_t)lat->nv);
    for (int e = 0; e < lat->nseg; e++) {
        const tt_uvlm_seg *g = &lat->seg[e];
        for (int k = 0; k < 3; k++) {
            f[3 * g->va + k] += 0.5 * fseg[3 * e + k];
            f[3 * g->vb + k] += 0.5 * fseg[3 * e + k];
        }
    }
}

void tt_uvlm_steady_free(tt_uvlm_steady *s)
{
    if (!s) return;
    free(s->gamma);
    free(s->f);
    free(s);
}

tt_mat *tt_uvlm_steady_matrix(const tt_uvlm_lattice *lat, const tt_mat *A0, const tt_mat *A0w)
{
    int K = lat->K, N = lat->nstrip;
    tt_mat *A = tt_mat_copy(A0);
    if (!A) return NULL;
    for (int t = 0; t < N; t++) {
        int r = tt_uvlm_te_ring(lat, t);
        for (int m = 0; m < lat->mw; m++)
            for (int i = 0; i < K; i++) TT_AT(A, i, r) += TT_AT(A0w, i, m * N + t);
    }
    return A;
}

/* The steady state for the circulations gamma (K), which it takes over. */
static int steady_finish(const tt_uvlm_lattice *lat, double *gamma, tt_uvlm_steady **out, tt_err *err)
{
    int K = lat->K;
    tt_uvlm_steady *st = calloc(1, sizeof *st);
    double *fseg = malloc(sizeof(double) * 3 * (size_t)lat->nseg);
    if (st) {
        st->gamma = gamma;
        st->f = malloc(sizeof(double) * 3 * (size_t)lat->nv);
    } else free(gamma);
    if (!st || !fseg || !st->f) {
        free(fseg);
        tt_uvlm_steady_free(st);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    st->loaded = 0;
    for (int i = 0; i < K; i++) {
        if (fabs(st->gamma[i]) > TT_UVLM_UNLOADED * lat->cref) st->loaded = 1;
        else st->gamma[i] = 0.0;
    }
    tt_uvlm_kj_forces(lat, lat->zeta, st->gamma, fseg, st->f);
    for (int k = 0; k < 3; k++) st->force[k] = 0;
    for (int v = 0; v < lat->nv; v++)
        for (int k = 0; k < 3; k++) st->force[k] += st->f[3 * v + k];
    free(fseg);
    *out = st;
    return TT_OK;
}

/* Right-hand side: minus the onset flow through the (turned) normals. */
static void steady_rhs(const tt_uvlm_lattice *lat, double *b)
{
    for (int i = 0; i < lat->K; i++) {
        double c[3], n[3], nb[3];
        tt_uvlm_ring_geom(lat, lat->zeta, i, c, n, NULL);
        tt_uvlm_onset_normal(lat, tt_uvlm_ring_surf(lat, i), n, nb);
        b[i] = -(nb[0] * lat->uinf[0] + nb[1] * lat->uinf[1] + nb[2] * lat->uinf[2]);
    }
}

int tt_uvlm_steady_solve(const tt_uvlm_lattice *lat, const tt_mat *A0, const tt_mat *A0w,
                         tt_uvlm_steady **out, tt_err *err)
{
    int K = lat->K, rc;
    *out = NULL;
    tt_mat *A = tt_uvlm_steady_matrix(lat, A0, A0w), *b = tt_mat_alloc(K, 1);
    double *gamma = malloc(sizeof(double) * (size_t)K);
    if (!A || !b || !gamma) {
        rc = TT_ERR(err, TT_ENOMEM, "out of memory");
        free(gamma);
    } else {
        steady_rhs(lat, b->a);
        rc = tt_linalg_solve(A, b, err);
        if (!rc) {
            memcpy(gamma, b->a, sizeof(double) * (size_t)K);
            rc = steady_finish(lat, gamma, out, err);
        } else free(gamma);
    }
    tt_mat_free(A);
    tt_mat_free(b);
    return rc;
}

int tt_uvlm_steady_from_inverse(const tt_uvlm_lattice *lat, const tt_mat *Si, tt_uvlm_steady **out,
                                tt_err *err)
{
    int K = lat->K;
    *out = NULL;
    double *b = malloc(sizeof(double) * (size_t)K), *gamma = malloc(sizeof(double) * (size_t)K);
    if (!b || !gamma) {
        free(b);
        free(gamma);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    steady_rhs(lat, b);
    tt_mat bm = { K, 1, b }, gm = { K, 1, gamma };
    tt_linalg_gemm('N', 'N', 1.0, Si, &bm, 0.0, &gm);
    free(b);
    return steady_finish(lat, gamma, out, err);
}

void tt_uvlm_steady_cl(const tt_uvlm_lattice *lat, const tt_uvlm_steady *st, double *cl, double *cl_pivot)
{
    double lp = 0, ap = 0;
    for (int s = 0; s < lat->nsurf; s++) {
        const tt_uvlm_surf *ls = &lat->s[s];
        double e[3], f[3] = {0, 0, 0}, d = tt_v3_dot(ls->n0, lat->uinf);
        for (int k = 0; k < 3; k++) e[k] = ls->n0[k] - d * lat->uinf[k];
        double l = tt_v3_norm(e);
        int nvs = (ls->M + 1) * (ls->N + 1);
        for (int v = ls->v0; v < ls->v0 + nvs; v++)
            for (int k = 0; k < 3; k++) f[k] += st->f[3 * v + k];
        double lift = l > 0 ? tt_v3_dot(f, e) / l : 0;
        cl[s] = ls->area > 0 ? lift / (0.5 * ls->area) : 0;
        if (ls->pivot) {
            lp += lift;
            ap += ls->area;
        }
    }
    *cl_pivot = ap > 0 ? lp / (0.5 * ap) : NAN;
}
