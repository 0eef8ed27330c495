/* Linearisation of the UVLM about the loaded steady state, projected on
 * the structural modes (physics.md 4.3, 4.6):
 *  - boundary condition: normal wash of the modal velocities, and the
 *    change of n . (free stream + induced velocity of the steady
 *    circulation) with the geometry (AIC change times Gamma0 and normals
 *    rotated in the total steady flow), by central differences along each
 *    mode (the directional derivative is all the modal model needs);
 *  - Kutta-Joukowski forces: perturbation circulation in the steady
 *    velocity, steady circulation in the perturbation induced velocity
 *    (bound and wake), rotation and displacement of the loaded segments,
 *    in-plane velocities of the loaded segments; dGamma/dt (added-mass)
 *    force along the ring normals;
 *  - follower-force stiffness of the steady vertex loads through the
 *    quadratic mode components (option quadratic).
 * Dropping chordwise forces projects each vertex's modal displacement on
 * the plane normal to its surface's chord. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "uvlm.h"

tt_uvlm_modal *tt_uvlm_modal_alloc(int n, int nv, int quadratic)
{
    tt_uvlm_modal *md = calloc(1, sizeof *md);
    if (!md) return NULL;
    md->n = n;
    md->nv = nv;
    md->omega = calloc((size_t)n + 1, sizeof(double));
    md->damp = calloc((size_t)n + 1, sizeof(double));
    md->u = calloc(3 * (size_t)n * nv + 1, sizeof(double));
    if (quadratic) md->psi = calloc(3 * (size_t)n * n * nv + 1, sizeof(double));
    if (!md->omega || !md->damp || !md->u || (quadratic && !md->psi)) {
        tt_uvlm_modal_free(md);
        return NULL;
    }
    return md;
}

void tt_uvlm_modal_free(tt_uvlm_modal *md)
{
    if (!md) return;
    free(md->omega);
    free(md->damp);
    free(md->u);
    free(md->psi);
    free(md);
}

/* Segment e of surface s: end vertices and the rings whose circulation it
 * carries (ring index, or -1-w for wake ring w of the first row). */
typedef struct { int va, vb, nr, r[2]; double sg[2]; } seg_t;

static int nseg_surf(const tt_uvlm_surf *ls) { return (ls->M + 1) * ls->N + ls->M * (ls->N + 1); }

static void seg_info(const tt_uvlm_lattice *lat, int s, int e, seg_t *g)
{
    const tt_uvlm_surf *ls = &lat->s[s];
    int M = ls->M, N = ls->N, N1 = N + 1;
    g->nr = 0;
    if (e < (M + 1) * N) {
        int i = e / N, j = e % N;
        g->va = ls->v0 + i * N1 + j;
        g->vb = g->va + 1;
        if (i < M) { g->r[g->nr] = ls->r0 + i * N + j; g->sg[g->nr++] = 1; }
        else { g->r[g->nr] = -1 - (ls->t0 + j); g->sg[g->nr++] = 1; }
        if (i > 0) { g->r[g->nr] = ls->r0 + (i - 1) * N + j; g->sg[g->nr++] = -1; }
    } else {
        e -= (M + 1) * N;
        int i = e / N1, j = e % N1;
        g->va = ls->v0 + i * N1 + j;
        g->vb = g->va + N1;
        if (j > 0) { g->r[g->nr] = ls->r0 + i * N + j - 1; g->sg[g->nr++] = 1; }
        if (j < N) { g->r[g->nr] = ls->r0 + i * N + j; g->sg[g->nr++] = -1; }
    }
}

/* Steady circulation of a segment; the first wake row carries the
 * trailing-edge circulation, so the trailing edge itself carries none. */
static double seg_gamma0(const tt_uvlm_lattice *lat, const seg_t *g, const double *gamma0)
{
    double v = 0;
    for (int q = 0; q < g->nr; q++)
        v += g->sg[q] * gamma0[g->r[q] >= 0 ? g->r[q] : tt_uvlm_te_ring(lat, -1 - g->r[q])];
    return v;
}


void tt_uvlm_sys_free(tt_uvlm_sys *s)
{
    if (!s) return;
    tt_mat *m[] = {s->A0, s->A0w, s->Bz, s->Bv, s->Fg, s->Fw, s->Fd, s->Fz, s->Fv,
                   s->SY, s->FgY, s->FdY, s->FwS, s->SX, s->FgX, s->FdX};
    for (size_t i = 0; i < sizeof m / sizeof m[0]; i++) tt_mat_free(m[i]);
    free(s->omega);
    free(s->damp);
    free(s->gstruct);
    free(s->te);
    tt_uvlm_steady_free(s->st);
    free(s);
}

/* Boundary-condition residual n . U at every collocation point for vertices zeta. */
static void bc_residual(const tt_uvlm_lattice *lat, const double *zeta, const double *gamma0,
                        int loaded, double *g)
{
#pragma omp parallel for schedule(dynamic, 8)
    for (int i = 0; i < lat->K; i++) {
        double c[3], n[3], u[3];
        tt_uvlm_ring_geom(lat, zeta, i, c, n, NULL);
        if (loaded) tt_uvlm_steady_vel(lat, zeta, gamma0, c, u);
        else memcpy(u, lat->uinf, sizeof u);
        g[i] = tt_v3_dot(n, u);
    }
}

int tt_uvlm_linearise(const tt_uvlm_lattice *lat, const tt_uvlm_modal *md, const tt_uvlm_opts *o,
                      tt_uvlm_sys **out, tt_err *err)
{
    int rc = TT_OK;
    *out = NULL;
    if (md->nv != lat->nv)
        return TT_ERR(err, TT_EINVAL, "uvlm: modes given at %d vertices, lattice has %d", md->nv, lat->nv);
    tt_uvlm_sys *S = calloc(1, sizeof *S);
    if (!S) return TT_ERR(err, TT_ENOMEM, "uvlm: out of memory");
    int n = md->n, K = lat->K, Kw = tt_uvlm_nwake(lat), N = lat->nstrip, mw = lat->mw, nv = lat->nv;
    S->lat = lat;
    S->opt = *o;
    S->n = n;
    S->K = K;
    S->Kw = Kw;
    S->N = N;
    S->mw = mw;
    double *Pu = NULL, *zp = NULL, *ga = NULL, *gb = NULL, *fa = NULL, *fb = NULL, *U0 = NULL;
    tt_mat *X = NULL;
    S->omega = malloc(sizeof(double) * ((size_t)n + 1));
    S->damp = malloc(sizeof(double) * ((size_t)n + 1));
    S->te = malloc(sizeof(int) * ((size_t)N + 1));
    S->gstruct = calloc((size_t)n + 1, sizeof(double));
    if (!S->omega || !S->damp || !S->te || !S->gstruct) goto nomem;
    memcpy(S->omega, md->omega, sizeof(double) * n);
    memcpy(S->damp, md->damp, sizeof(double) * n);
    for (int t = 0; t < N; t++) S->te[t] = tt_uvlm_te_ring(lat, t);
    if ((rc = tt_uvlm_aic(lat, &S->A0, &S->A0w, err))) goto fail;
    if ((rc = tt_uvlm_steady_solve(lat, S->A0, S->A0w, &S->st, err))) goto fail;
    const double *g0 = S->st->gamma;
    int loaded = S->st->loaded;

    S->Bz = tt_mat_alloc(K, n);
    S->Bv = tt_mat_alloc(K, n);
    S->Fg = tt_mat_alloc(n, K);
    S->Fw = tt_mat_alloc(n, Kw);
    S->Fd = tt_mat_alloc(n, K);
    S->Fz = tt_mat_alloc(n, n);
    S->Fv = tt_mat_alloc(n, n);
    Pu = malloc(sizeof(double) * 3 * (size_t)n * nv);
    zp = malloc(sizeof(double) * 3 * (size_t)nv);
    ga = malloc(sizeof(double) * (size_t)K);
    gb = malloc(sizeof(double) * (size_t)K);
    fa = malloc(sizeof(double) * 3 * (size_t)nv);
    fb = malloc(sizeof(double) * 3 * (size_t)nv);
    if (!S->Bz || !S->Bv || !S->Fg || !S->Fw || !S->Fd || !S->Fz || !S->Fv || !Pu || !zp || !ga ||
        !gb || !fa || !fb)
        goto nomem;

    /* modal displacements seen by the forces (chordwise part dropped on request) */
    memcpy(Pu, md->u, sizeof(double) * 3 * (size_t)n * nv);
    if (!o->chordwise)
        for (int s = 0; s < lat->nsurf; s++) {
            const tt_uvlm_surf *ls = &lat->s[s];
            int nvs = (ls->M + 1) * (ls->N + 1);
            for (int j = 0; j < n; j++)
                for (int v = ls->v0; v < ls->v0 + nvs; v++) {
                    double *u = Pu + 3 * ((size_t)j * nv + v), d = tt_v3_dot(u, ls->cdir);
                    for (int k = 0; k < 3; k++) u[k] -= d * ls->cdir[k];
                }
        }
#define UV(arr, j, v) ((arr) + 3 * ((size_t)(j) * nv + (v)))

    /* boundary condition: modal velocity and geometry */
    for (int i = 0; i < K; i++) {
        double c[3], nn[3], area;
        int cv[4];
        tt_uvlm_ring_geom(lat, lat->zeta, i, c, nn, &area);
        tt_uvlm_ring_corners(lat, i, cv);
        for (int j = 0; j < n; j++) {
            double uc[3] = {0, 0, 0}, pc[3] = {0, 0, 0};
            for (int q = 0; q < 4; q++)
                for (int k = 0; k < 3; k++) {
                    uc[k] += 0.25 * UV(md->u, j, cv[q])[k];
                    pc[k] += 0.25 * UV(Pu, j, cv[q])[k];
                }
            TT_AT(S->Bv, i, j) = -tt_v3_dot(nn, uc);
            TT_AT(S->Fd, j, i) = area * tt_v3_dot(nn, pc);
        }
    }
    for (int j = 0; j < n; j++) {
        double umax = 0;
        for (int v = 0; v < nv; v++)
            for (int k = 0; k < 3; k++) umax = fmax(umax, fabs(UV(md->u, j, v)[k]));
        if (umax == 0) continue;
        double eps = 1e-5 * lat->cref / umax;
        for (int sgn = 0; sgn < 2; sgn++) {
            double e = sgn ? -eps : eps;
            for (int v = 0; v < 3 * nv; v++) zp[v] = lat->zeta[v] + e * md->u[3 * (size_t)j * nv + v];
            bc_residual(lat, zp, g0, loaded, sgn ? gb : ga);
            if (loaded) tt_uvlm_kj_forces(lat, zp, g0, sgn ? fb : fa);
        }
        for (int i = 0; i < K; i++) TT_AT(S->Bz, i, j) = (ga[i] - gb[i]) / (2 * eps);
        if (loaded)
            for (int jj = 0; jj < n; jj++) {
                double q = 0;
                for (int v = 0; v < nv; v++)
                    for (int k = 0; k < 3; k++) q += (fa[3 * v + k] - fb[3 * v + k]) * UV(Pu, jj, v)[k];
                TT_AT(S->Fz, jj, j) = q / (2 * eps);
            }
    }
    /* follower-force stiffness of the steady loads */
    if (loaded && o->quadratic && md->psi)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++) {
                double q = 0;
                for (int v = 0; v < nv; v++) {
                    const double *ps = md->psi + 3 * (((size_t)j * n + k) * nv + v);
                    double pp[3];
                    memcpy(pp, ps, sizeof pp);
                    if (!o->chordwise) {
                        const tt_uvlm_surf *ls = lat->s;
                        for (int s = 0; s < lat->nsurf; s++)
                            if (v >= lat->s[s].v0) ls = &lat->s[s];
                        double d = tt_v3_dot(pp, ls->cdir);
                        for (int c = 0; c < 3; c++) pp[c] -= d * ls->cdir[c];
                    }
                    q += tt_v3_dot(S->st->f + 3 * v, pp);
                }
                TT_AT(S->Fz, j, k) += q;
            }

    /* Kutta-Joukowski: per segment, with the steady total velocity U0 at its midpoint */
    int nsegt = 0;
    for (int s = 0; s < lat->nsurf; s++) nsegt += nseg_surf(&lat->s[s]);
    seg_t *sg = malloc(sizeof *sg * (size_t)nsegt);
    U0 = malloc(sizeof(double) * 3 * (size_t)nsegt);
    double *W = loaded ? malloc(sizeof(double) * 3 * (size_t)nsegt * n) : NULL;
    if (!sg || !U0 || (loaded && !W)) { free(sg); free(W); goto nomem; }
    for (int s = 0, e0 = 0; s < lat->nsurf; s++) {
        int ns = nseg_surf(&lat->s[s]);
        for (int e = 0; e < ns; e++) seg_info(lat, s, e, &sg[e0 + e]);
        e0 += ns;
    }
#pragma omp parallel for schedule(dynamic, 8)
    for (int e = 0; e < nsegt; e++) {
        const double *a = lat->zeta + 3 * sg[e].va, *b = lat->zeta + 3 * sg[e].vb;
        double mid[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
        if (loaded) tt_uvlm_steady_vel(lat, lat->zeta, g0, mid, U0 + 3 * e);
        else memcpy(U0 + 3 * e, lat->uinf, 3 * sizeof(double));
    }
    for (int e = 0; e < nsegt; e++) {
        const seg_t *g = &sg[e];
        const double *a = lat->zeta + 3 * g->va, *b = lat->zeta + 3 * g->vb;
        double l[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, vl[3];
        tt_v3_cross(U0 + 3 * e, l, vl);
        double gs0 = seg_gamma0(lat, g, g0);
        for (int j = 0; j < n; j++) {
            double ub[3];
            for (int k = 0; k < 3; k++) ub[k] = 0.5 * (UV(Pu, j, g->va)[k] + UV(Pu, j, g->vb)[k]);
            double q = tt_v3_dot(vl, ub);
            for (int c = 0; c < g->nr; c++) {
                if (g->r[c] >= 0) TT_AT(S->Fg, j, g->r[c]) += g->sg[c] * q;
                else TT_AT(S->Fw, j, -1 - g->r[c]) += g->sg[c] * q;
            }
            if (gs0 != 0.0) {
                double lu[3];
                tt_v3_cross(l, ub, lu);
                for (int k = 0; k < 3; k++) W[3 * ((size_t)e * n + j) + k] = gs0 * lu[k];
                /* in-plane (and any) velocity of the loaded segment: -Gamma0 (v x l) */
                for (int jk = 0; jk < n; jk++) {
                    double vk[3], vkl[3];
                    for (int k = 0; k < 3; k++) vk[k] = 0.5 * (UV(md->u, jk, g->va)[k] + UV(md->u, jk, g->vb)[k]);
                    tt_v3_cross(vk, l, vkl);
                    TT_AT(S->Fv, j, jk) -= gs0 * tt_v3_dot(vkl, ub);
                }
            } else if (loaded)
                for (int k = 0; k < 3; k++) W[3 * ((size_t)e * n + j) + k] = 0;
        }
    }
    /* steady circulation in the velocity induced by perturbation rings */
    if (loaded) {
#pragma omp parallel for schedule(dynamic, 4)
        for (int r = 0; r < K + Kw; r++) {
            double q[4][3];
            if (r < K) {
                int cv[4];
                tt_uvlm_ring_corners(lat, r, cv);
                for (int c = 0; c < 4; c++) memcpy(q[c], lat->zeta + 3 * cv[c], sizeof q[c]);
            } else tt_uvlm_wake_ring(lat, lat->zeta, (r - K) / N, (r - K) % N, q);
            double *acc = calloc((size_t)n, sizeof(double));
            if (!acc) continue;
            for (int e = 0; e < nsegt; e++) {
                if (seg_gamma0(lat, &sg[e], g0) == 0.0) continue;
                const double *a = lat->zeta + 3 * sg[e].va, *b = lat->zeta + 3 * sg[e].vb;
                double mid[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])}, u[3] = {0, 0, 0};
                tt_uvlm_ring_vel(q, mid, lat->core, lat->floor, u);
                for (int j = 0; j < n; j++) acc[j] += tt_v3_dot(W + 3 * ((size_t)e * n + j), u);
            }
            for (int j = 0; j < n; j++) {
                if (r < K) TT_AT(S->Fg, j, r) += acc[j];
                else TT_AT(S->Fw, j, r - K) += acc[j];
            }
            free(acc);
        }
    }
    free(sg);
    free(W);

    /* Reduced pieces: X = A0^-1 [Bz Bv A0w] */
    X = tt_mat_alloc(K, 2 * n + Kw);
    tt_mat *LU = tt_mat_copy(S->A0);
    if (!X || !LU) { tt_mat_free(LU); goto nomem; }
    memcpy(X->a, S->Bz->a, sizeof(double) * (size_t)K * n);
    memcpy(X->a + (size_t)K * n, S->Bv->a, sizeof(double) * (size_t)K * n);
    memcpy(X->a + (size_t)2 * K * n, S->A0w->a, sizeof(double) * (size_t)K * Kw);
    rc = tt_linalg_solve(LU, X, err);
    tt_mat_free(LU);
    if (rc) goto fail;
    S->SY = tt_mat_alloc(N, Kw);
    S->FgY = tt_mat_alloc(n, Kw);
    S->FdY = tt_mat_alloc(n, Kw);
    S->FwS = tt_mat_copy(S->Fw);
    S->SX = tt_mat_alloc(N, 2 * n);
    S->FgX = tt_mat_alloc(n, 2 * n);
    S->FdX = tt_mat_alloc(n, 2 * n);
    if (!S->SY || !S->FgY || !S->FdY || !S->FwS || !S->SX || !S->FgX || !S->FdX) goto nomem;
    for (int c = 0; c < 2 * n + Kw; c++)
        for (int t = 0; t < N; t++) {
            double v = TT_AT(X, S->te[t], c);
            if (c < 2 * n) TT_AT(S->SX, t, c) = v;
            else TT_AT(S->SY, t, c - 2 * n) = v;
        }
    {
        tt_mat Xx = {K, 2 * n, X->a}, Xy = {K, Kw, X->a + (size_t)2 * K * n};
        tt_linalg_gemm('N', 'N', 1.0, S->Fg, &Xx, 0.0, S->FgX);
        tt_linalg_gemm('N', 'N', 1.0, S->Fd, &Xx, 0.0, S->FdX);
        tt_linalg_gemm('N', 'N', 1.0, S->Fg, &Xy, 0.0, S->FgY);
        tt_linalg_gemm('N', 'N', 1.0, S->Fd, &Xy, 0.0, S->FdY);
    }
    tt_mat_free(X);
    free(Pu); free(zp); free(ga); free(gb); free(fa); free(fb); free(U0);
    *out = S;
    return TT_OK;
nomem:
    rc = TT_ERR(err, TT_ENOMEM, "uvlm: out of memory");
fail:
    tt_mat_free(X);
    free(Pu); free(zp); free(ga); free(gb); free(fa); free(fb); free(U0);
    tt_uvlm_sys_free(S);
    return rc;
}
#undef UV
