/* Discrete-time state space of the coupled UVLM (ttail-methods(7) 5.5, 5.7):
 * E x(n+1) = A x(n) with x = [g, gw, g(n-1), xi, xidot, xiddot, h], the wake a
 * CFL-1 delay line (h: the modal history its convected shape needs),
 * dGamma/dt by backward differences and the modal structure integrated by
 * Newmark's method; and a time-marching solver of the rigid lattice for
 * indicial responses. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "uvlm_priv.h"

/* Past modal coordinates xi(n-1) .. xi(n-mw+1) kept for the convected
 * wake's shape (none when it is frozen or the lattice unloaded). */
static int history_rows(const tt_uvlm_sys *s)
{
    return s->nwm ? s->wrow[s->nwm - 1] - 1 : 0;
}

int tt_uvlm_ss_size(const tt_uvlm_sys *s)
{
    return s->K + s->Kw + (s->opt.order == 2 ? s->K : 0) + 3 * s->n + s->n * history_rows(s);
}

int tt_uvlm_statespace(const tt_uvlm_sys *S, double V, double rho, tt_mat **Ep, tt_mat **Ap,
                       tt_err *err)
{
    int K = S->K, Kw = S->Kw, N = S->N, n = S->n, ns = tt_uvlm_ss_size(S);
    int og = 0, ow = K, op = K + Kw, ox = op + (S->opt.order == 2 ? K : 0), ov = ox + n, oa = ov + n;
    int oh = oa + n, nh = history_rows(S);
    if (!(V > 0) || !(rho > 0)) return TT_ERR(err, TT_EINVAL, "V and rho must be positive");
    for (int j = 0; j < n; j++)
        if (S->gstruct[j] != 0)
            return TT_ERR(err, TT_EINVAL, "structural damping has no real discrete-time form");
    tt_mat *E = tt_mat_alloc(ns, ns), *A = tt_mat_alloc(ns, ns);
    if (!E || !A) {
        tt_mat_free(E);
        tt_mat_free(A);
        return TT_ERR(err, TT_ENOMEM, "out of memory for %d states", ns);
    }
    double dt = S->lat->dxw / V, q = rho * V * V, dx = S->lat->dxw;
    double gm = 0.5 + S->opt.newmark_damp, be = 0.25 * (gm + 0.5) * (gm + 0.5);
    /* boundary condition at n+1 */
    for (int i = 0; i < K; i++) {
        for (int r = 0; r < K; r++) TT_AT(E, og + i, og + r) = TT_AT(S->A0, i, r);
        for (int r = 0; r < Kw; r++) TT_AT(E, og + i, ow + r) = TT_AT(S->A0w, i, r);
        for (int j = 0; j < n; j++) {
            TT_AT(E, og + i, ox + j) = TT_AT(S->Bz, i, j);
            TT_AT(E, og + i, ov + j) = TT_AT(S->Bv, i, j) / V;
        }
    }
    /* wake delay line */
    for (int r = 0; r < Kw; r++) {
        TT_AT(E, ow + r, ow + r) = 1.0;
        if (r < N) TT_AT(A, ow + r, og + S->te[r]) = 1.0;
        else TT_AT(A, ow + r, ow + r - N) = 1.0;
    }
    if (S->opt.order == 2)
        for (int r = 0; r < K; r++) {
            TT_AT(E, op + r, op + r) = 1.0;
            TT_AT(A, op + r, og + r) = 1.0;
        }
    for (int j = 0; j < n; j++) {
        /* Newmark displacement and velocity updates */
        TT_AT(E, ox + j, ox + j) = 1.0;
        TT_AT(E, ox + j, oa + j) = -dt * dt * be;
        TT_AT(A, ox + j, ox + j) = 1.0;
        TT_AT(A, ox + j, ov + j) = dt;
        TT_AT(A, ox + j, oa + j) = dt * dt * (0.5 - be);
        TT_AT(E, ov + j, ov + j) = 1.0;
        TT_AT(E, ov + j, oa + j) = -dt * gm;
        TT_AT(A, ov + j, ov + j) = 1.0;
        TT_AT(A, ov + j, oa + j) = dt * (1 - gm);
        /* modal equation with the aerodynamic force at n+1 */
        int row = oa + j;
        TT_AT(E, row, oa + j) = 1.0;
        TT_AT(E, row, ov + j) = 2 * S->damp[j] * S->omega[j];
        TT_AT(E, row, ox + j) = S->omega[j] * S->omega[j];
        double c0 = S->opt.order == 2 ? 1.5 : 1.0;
        for (int r = 0; r < K; r++) {
            double fd = TT_AT(S->Fd, j, r) / dx;
            TT_AT(E, row, og + r) -= q * (TT_AT(S->Fg, j, r) + c0 * fd);
            if (S->opt.order == 2) {
                TT_AT(A, row, og + r) = q * (-2.0 * fd);
                TT_AT(A, row, op + r) = q * (0.5 * fd);
            } else
                TT_AT(A, row, og + r) = q * (-fd);
        }
        for (int r = 0; r < Kw; r++) TT_AT(E, row, ow + r) -= q * TT_AT(S->Fw, j, r);
        for (int k = 0; k < n; k++) {
            TT_AT(E, row, ox + k) -= q * TT_AT(S->Fz, j, k);
            TT_AT(E, row, ov + k) -= q * TT_AT(S->Fv, j, k) / V;
        }
    }
    /* the convected wake: node row p carries xi(n+1-p), i.e. xi(n) for
     * p = 1 and history state p-1 beyond; it enters the boundary condition
     * and the force at n+1 from the right-hand side */
    for (int r = 0; r < nh; r++)
        for (int j = 0; j < n; j++) {
            TT_AT(E, oh + r * n + j, oh + r * n + j) = 1.0;
            TT_AT(A, oh + r * n + j, r ? oh + (r - 1) * n + j : ox + j) = 1.0;
        }
    for (int i = 0; i < S->nwm; i++) {
        int p = S->wrow[i], col0 = p == 1 ? ox : oh + (p - 2) * n;
        for (int k = 0; k < n; k++) {
            for (int c = 0; c < K; c++) TT_AT(A, og + c, col0 + k) -= TT_AT(S->Dz, c, i * n + k);
            for (int j = 0; j < n; j++) TT_AT(A, oa + j, col0 + k) += q * TT_AT(S->Ez, j, i * n + k);
        }
    }
    *Ep = E;
    *Ap = A;
    return TT_OK;
}

int tt_uvlm_march_step(const tt_uvlm_lattice *lat, const tt_mat *A0, const tt_mat *A0w,
                       const double *w, int order, int nsteps, const double dir[3],
                       const int *rings, int nrings, double *F, tt_err *err)
{
    int K = lat->K, Kw = tt_uvlm_nwake(lat), N = lat->nstrip, rc = TT_OK;
    tt_mat *Ai = tt_mat_copy(A0);
    double *g = calloc((size_t)K, sizeof *g), *gp = calloc((size_t)K, sizeof *gp),
           *gpp = calloc((size_t)K, sizeof *gpp), *gw = calloc((size_t)Kw + 1, sizeof *gw),
           *rhs = malloc(sizeof(double) * (size_t)K);
    if (!Ai || !g || !gp || !gpp || !gw || !rhs) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    if ((rc = tt_linalg_inv(Ai, err))) goto done;
    for (int step = 0; step < nsteps; step++) {
        memcpy(gpp, gp, sizeof(double) * K);
        memcpy(gp, g, sizeof(double) * K);
        memmove(gw + N, gw, sizeof(double) * (size_t)(Kw - N));
        for (int t = 0; t < N; t++) gw[t] = gp[tt_uvlm_te_ring(lat, t)];
        for (int i = 0; i < K; i++) {
            double v = -w[i];
            for (int r = 0; r < Kw; r++) v -= TT_AT(A0w, i, r) * gw[r];
            rhs[i] = v;
        }
        for (int i = 0; i < K; i++) {
            double v = 0;
            for (int r = 0; r < K; r++) v += TT_AT(Ai, i, r) * rhs[r];
            g[i] = v;
        }
        /* forces of the selected rings: leading segment (plus the
         * surface's share of the trailing edge for the last row) in the
         * free stream, and dGamma/dt on the surface's share of the ring */
        double f = 0;
        for (int q = 0; q < nrings; q++) {
            int r = rings[q], cv[4], s = 0;
            while (s + 1 < lat->nsurf && lat->s[s + 1].r0 <= r) s++;
            const tt_uvlm_surf *ls = &lat->s[s];
            int i = (r - ls->r0) / ls->N, j = (r - ls->r0) % ls->N;
            tt_uvlm_ring_corners(lat, r, cv);
            const double *a = lat->zeta + 3 * cv[0], *b = lat->zeta + 3 * cv[1];
            const double *c = lat->zeta + 3 * cv[2], *d = lat->zeta + 3 * cv[3];
            double l[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, lt[3] = {c[0] - d[0], c[1] - d[1], c[2] - d[2]};
            double gs = g[r] - (i > 0 ? g[r - ls->N] : 0.0), u[3] = {lat->uinf[0], lat->uinf[1], lat->uinf[2]}, x[3];
            x[0] = u[1] * l[2] - u[2] * l[1];
            x[1] = u[2] * l[0] - u[0] * l[2];
            x[2] = u[0] * l[1] - u[1] * l[0];
            f += gs * (x[0] * dir[0] + x[1] * dir[1] + x[2] * dir[2]);
            if (i == ls->M - 1) {
                double gt = (lat->te_share ? TT_UVLM_TE_SHARE : 1.0) * (gw[ls->t0 + j] - g[r]);
                x[0] = u[1] * lt[2] - u[2] * lt[1];
                x[1] = u[2] * lt[0] - u[0] * lt[2];
                x[2] = u[0] * lt[1] - u[1] * lt[0];
                f += gt * (x[0] * dir[0] + x[1] * dir[1] + x[2] * dir[2]);
            }
            double cc[3], nn[3], area;
            tt_uvlm_ring_geom(lat, lat->zeta, r, cc, nn, &area);
            double gd = (order == 2 && step > 0) ? 1.5 * g[r] - 2 * gp[r] + 0.5 * gpp[r] : g[r] - gp[r];
            f += tt_uvlm_ring_share(lat, r) * area * gd / lat->dxw * (nn[0] * dir[0] + nn[1] * dir[1] + nn[2] * dir[2]);
        }
        F[step] = f;
        TT_CHECK_INTERRUPT(err);
    }
done:
    tt_mat_free(Ai);
    free(g);
    free(gp);
    free(gpp);
    free(gw);
    free(rhs);
    return rc;
}
