/* Stability of the coupled UVLM without the dense eigenproblem of the full
 * aerodynamic state. At CFL 1 the wake is a delay line, so in the z (or
 * Laplace) domain every wake row is the trailing-edge circulation times a
 * known factor; the bound circulation then follows from a Woodbury update
 * of A0^-1 in the trailing-edge strips only, and the flutter equation is
 * an n x n nonlinear eigenproblem in the structural modes, solved by
 * Newton's method (successive linear problems) from the in-vacuo roots. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "uvlm.h"

/* Factor of wake row m, and dGamma/dt per unit travel, at s = p/V. */
static void wake_factors(const tt_uvlm_sys *S, double complex s, double complex *c,
                         double complex *dfac)
{
    const tt_uvlm_lattice *lat = S->lat;
    double dx = lat->dxw;
    if (S->opt.convection == TT_UVLM_EXACT) {
        /* row m spans (m + 1/4 .. m + 5/4) dx behind the trailing edge: its
         * circulation was shed (m + 3/4) dx / V ago */
        for (int m = 0; m < S->mw; m++) c[m] = cexp(-s * (m + 0.75) * dx);
        *dfac = s;
    } else {
        double complex zi = cexp(-s * dx), f = zi;
        for (int m = 0; m < S->mw; m++) { c[m] = f; f *= zi; }
        *dfac = (S->opt.order == 2 ? 0.5 * (3.0 - 4.0 * zi + zi * zi) : 1.0 - zi) / dx;
    }
}

/* Small dense complex solve A X = B (A n x n overwritten), partial
 * pivoting. Written out because it runs thousands of times per sweep on
 * matrices of a few dozen rows, inside the per-mode threads, where a
 * threaded BLAS costs far more than the arithmetic. */
static int small_csolve(tt_cmat *A, tt_cmat *B, tt_err *err)
{
    int n = A->rows, m = B->cols;
    for (int k = 0; k < n; k++) {
        int piv = k;
        double big = cabs(TT_AT(A, k, k));
        for (int i = k + 1; i < n; i++)
            if (cabs(TT_AT(A, i, k)) > big) { big = cabs(TT_AT(A, i, k)); piv = i; }
        if (big == 0) return TT_ERR(err, TT_ESING, "singular wake system (column %d)", k + 1);
        if (piv != k) {
            for (int j = 0; j < n; j++) { double complex t = TT_AT(A, k, j); TT_AT(A, k, j) = TT_AT(A, piv, j); TT_AT(A, piv, j) = t; }
            for (int j = 0; j < m; j++) { double complex t = TT_AT(B, k, j); TT_AT(B, k, j) = TT_AT(B, piv, j); TT_AT(B, piv, j) = t; }
        }
        double complex d = 1.0 / TT_AT(A, k, k);
        for (int i = k + 1; i < n; i++) {
            double complex f = TT_AT(A, i, k) * d;
            if (f == 0) continue;
            for (int j = k + 1; j < n; j++) TT_AT(A, i, j) -= f * TT_AT(A, k, j);
            for (int j = 0; j < m; j++) TT_AT(B, i, j) -= f * TT_AT(B, k, j);
        }
    }
    for (int j = 0; j < m; j++)
        for (int k = n - 1; k >= 0; k--) {
            double complex v = TT_AT(B, k, j);
            for (int i = k + 1; i < n; i++) v -= TT_AT(A, k, i) * TT_AT(B, i, j);
            TT_AT(B, k, j) = v / TT_AT(A, k, k);
        }
    return TT_OK;
}

int tt_uvlm_transfer(const tt_uvlm_sys *S, double complex sv, double complex sigma, tt_cmat *H,
                     tt_err *err)
{
    int n = S->n, N = S->N, mw = S->mw, rc = TT_OK;
    double complex *c = malloc(sizeof *c * (size_t)mw), dfac;
    tt_cmat *HN = tt_cmat_alloc(N, N), *Z = tt_cmat_alloc(N, 2 * n);
    double complex *FgY = calloc((size_t)n * N, sizeof *FgY), *FdY = calloc((size_t)n * N, sizeof *FdY),
                   *FwS = calloc((size_t)n * N, sizeof *FwS);
    if (!c || !HN || !Z || !FgY || !FdY || !FwS) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    if (isnan(creal(sigma))) sigma = sv;
    wake_factors(S, sv, c, &dfac);
    for (int t = 0; t < N; t++) TT_AT(HN, t, t) = 1.0;
    for (int m = 0; m < mw; m++) {
        double complex cm = c[m];
        for (int tc = 0; tc < N; tc++) {
            int col = m * N + tc;
            const double *sy = S->SY->a + (size_t)col * N;
            double complex *h = HN->a + (size_t)tc * N;
            for (int t = 0; t < N; t++) h[t] += cm * sy[t];
            for (int j = 0; j < n; j++) {
                FgY[j + tc * n] += cm * TT_AT(S->FgY, j, col);
                FdY[j + tc * n] += cm * TT_AT(S->FdY, j, col);
                FwS[j + tc * n] += cm * TT_AT(S->FwS, j, col);
            }
        }
    }
    for (int q = 0; q < 2 * n; q++)
        for (int t = 0; t < N; t++) TT_AT(Z, t, q) = TT_AT(S->SX, t, q);
    if ((rc = small_csolve(HN, Z, err))) goto done;
    for (int j = 0; j < n; j++)
        for (int k = 0; k < n; k++) {
            double complex hz = 0, hv = 0;
            for (int part = 0; part < 2; part++) {
                int q = part * n + k;
                double complex fg = TT_AT(S->FgX, j, q), fd = TT_AT(S->FdX, j, q), fw = 0;
                for (int t = 0; t < N; t++) {
                    double complex z = TT_AT(Z, t, q);
                    fg -= FgY[j + t * n] * z;
                    fd -= FdY[j + t * n] * z;
                    fw += FwS[j + t * n] * z;
                }
                double complex h = -(fg + dfac * fd) - fw;
                if (part == 0) hz = h; else hv = h;
            }
            TT_AT(H, j, k) = hz + TT_AT(S->Fz, j, k) + sigma * (hv + TT_AT(S->Fv, j, k));
        }
done:
    free(c);
    free(FgY);
    free(FdY);
    free(FwS);
    tt_cmat_free(HN);
    tt_cmat_free(Z);
    return rc;
}

/* Newmark in the z-domain: xidot = v(z) xi, xiddot = a(z) xi. */
static void newmark_va(double damp, double dt, double complex z, double complex *v, double complex *a)
{
    double g = 0.5 + damp, b = 0.25 * (g + 0.5) * (g + 0.5);
    double complex r = ((1 - g) + g * z) / (z - 1);
    *a = (z - 1) / (dt * dt * (r + (0.5 - b) + b * z));
    *v = dt * r * *a;
}

/* Flutter matrix T(p) (n x n), aerodynamic part scaled by lam. */
static int flutter_matrix_scaled(const tt_uvlm_sys *S, double V, double rho, double lam, double complex p,
                                 tt_cmat *T, tt_err *err)
{
    int n = S->n, rc;
    double complex s = p / V, vel, acc, sigma;
    if (S->opt.convection == TT_UVLM_EXACT) {
        vel = p;
        acc = p * p;
        sigma = s;
    } else {
        double dt = S->lat->dxw / V;
        newmark_va(S->opt.newmark_damp, dt, cexp(p * dt), &vel, &acc);
        sigma = vel / V;
    }
    if ((rc = tt_uvlm_transfer(S, s, sigma, T, err))) return rc;
    for (int j = 0; j < n; j++)
        for (int k = 0; k < n; k++) TT_AT(T, j, k) *= -lam * rho * V * V;
    for (int j = 0; j < n; j++)
        TT_AT(T, j, j) += acc + 2 * S->damp[j] * S->omega[j] * vel +
                          S->omega[j] * S->omega[j] * (1.0 + I * S->gstruct[j]);
    return TT_OK;
}

/* Newton's method of successive linear problems: T(p) x = mu T'(p) x,
 * p <- p - mu with the smallest |mu|. */
static int root_newton(const tt_uvlm_sys *S, double V, double rho, double lam, double complex *p,
                       tt_err *err)
{
    int n = S->n, rc = TT_OK;
    tt_cmat *T = tt_cmat_alloc(n, n), *Tp = tt_cmat_alloc(n, n), *Tm = tt_cmat_alloc(n, n);
    double complex *al = malloc(sizeof *al * (size_t)n), *be = malloc(sizeof *be * (size_t)n);
    if (!T || !Tp || !Tm || !al || !be) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    double complex z = *p;
    int it;
    for (it = 0; it < 60; it++) {
        double h = 1e-6 * cabs(z) + 1e-9;
        if ((rc = flutter_matrix_scaled(S, V, rho, lam, z, T, err)) ||
            (rc = flutter_matrix_scaled(S, V, rho, lam, z + h, Tp, err)) ||
            (rc = flutter_matrix_scaled(S, V, rho, lam, z - h, Tm, err)))
            goto done;
        for (int q = 0; q < n * n; q++) Tp->a[q] = (Tp->a[q] - Tm->a[q]) / (2 * h);
        if ((rc = tt_linalg_cggev(T, Tp, al, be, NULL, err))) goto done;
        double complex mu = 0;
        double best = INFINITY;
        for (int q = 0; q < n; q++) {
            if (cabs(be[q]) == 0) continue;
            double complex m = al[q] / be[q];
            if (cabs(m) < best) { best = cabs(m); mu = m; }
        }
        if (!isfinite(best)) { rc = TT_ERR(err, TT_ESING, "flutter matrix derivative is singular"); goto done; }
        z -= mu;
        if (best < 1e-12 * cabs(z)) break;
    }
    if (it == 60) rc = TT_ERR(err, TT_ECONV, "root at V = %g m/s did not converge", V);
    if (cimag(z) < 0) z = conj(z);
    *p = z;
done:
    tt_cmat_free(T);
    tt_cmat_free(Tp);
    tt_cmat_free(Tm);
    free(al);
    free(be);
    return rc;
}

int tt_uvlm_root(const tt_uvlm_sys *S, double V, double rho, double complex *p, tt_err *err)
{
    return root_newton(S, V, rho, 1.0, p, err);
}

void tt_uvlm_sweep_free(tt_uvlm_sweep *w)
{
    if (!w) return;
    free(w->V);
    free(w->p);
    free(w);
}

/* Continue the root of one mode from (V0, p0) to V1, halving the step
 * when Newton fails or jumps. */
static int track(const tt_uvlm_sys *S, double rho, double V0, double complex p0, double V1,
                 double complex *p1, tt_err *err)
{
    double Va = V0, step = V1 - V0;
    double complex pa = p0;
    int guard = 0;
    while (Va < V1 - 1e-12 * V1 && guard++ < 200) {
        double Vb = fmin(V1, Va + step);
        double complex pb = pa;
        tt_err e2;
        tt_err_clear(&e2);
        int rc = tt_uvlm_root(S, Vb, rho, &pb, &e2);
        if (rc == TT_EINTR || rc == TT_ENOMEM) { *err = e2; return rc; }
        if (rc || cabs(pb - pa) > 0.25 * cabs(pa) + 1e-9) {
            step *= 0.5;
            if (step < 1e-6 * V1) { *err = e2; if (!rc) TT_ERR(err, TT_ECONV, "mode lost at %g m/s", Vb); return err->code; }
            continue;
        }
        Va = Vb;
        pa = pb;
        step *= 1.5;
        TT_CHECK_INTERRUPT(err);
    }
    *p1 = pa;
    return TT_OK;
}

int tt_uvlm_flutter(const tt_uvlm_sys *S, const double *V, int nV, double rho, double bref,
                    double vtol, tt_uvlm_sweep **out, tt_err *err)
{
    int n = S->n, rc = TT_OK;
    double complex *start = NULL;
    int *mrc = NULL;
    tt_err *merr = NULL;
    *out = NULL;
    for (int i = 0; i < nV; i++)
        if (!(V[i] > 0) || (i && V[i] <= V[i - 1]))
            return TT_ERR(err, TT_EINVAL, "speeds must be positive and increasing");
    tt_uvlm_sweep *w = calloc(1, sizeof *w);
    if (!w) return TT_ERR(err, TT_ENOMEM, "out of memory");
    w->n = n;
    w->nV = nV;
    w->V = malloc(sizeof(double) * (size_t)nV);
    w->p = malloc(sizeof(double complex) * (size_t)nV * n);
    if (!w->V || !w->p) { tt_uvlm_sweep_free(w); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    memcpy(w->V, V, sizeof(double) * nV);
    start = malloc(sizeof *start * (size_t)n);
    mrc = calloc((size_t)n, sizeof *mrc);
    merr = calloc((size_t)n, sizeof *merr);
    if (!start || !mrc || !merr) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto fail; }
    /* every mode is tracked on its own, so the modes run in parallel */
#pragma omp parallel for schedule(dynamic, 1)
    for (int j = 0; j < n; j++) {
        /* start from the in-vacuo root at the first speed: a much lower speed
         * would put the high modes at reduced frequencies the wake rows cannot
         * resolve */
        double V0 = V[0], om = S->omega[j], ze = S->damp[j];
        double complex p = -ze * om + I * om * sqrt(fmax(0, 1 - ze * ze));
        if (S->opt.convection == TT_UVLM_DISCRETE) {
            double dt = S->lat->dxw / V0;
            p = I * 2.0 / dt * atan(om * dt / 2) - ze * om;
        }
        tt_err_clear(&merr[j]);
        /* switch the aerodynamics on gradually at the first speed, so every
         * root is followed continuously from its in-vacuo value */
        for (int step = 1; step <= 4 && !mrc[j]; step++) mrc[j] = root_newton(S, V0, rho, step / 4.0, &p, &merr[j]);
        start[j] = p;
        double Vp = V0;
        for (int i = 0; i < nV && !mrc[j]; i++) {
            mrc[j] = track(S, rho, Vp, p, V[i], &p, &merr[j]);
            w->p[(size_t)j * nV + i] = p;
            Vp = V[i];
        }
    }
    for (int j = 0; j < n; j++)
        if (mrc[j]) { rc = mrc[j]; *err = merr[j]; goto fail; }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < j; i++)
            if (cabs(start[i] - start[j]) < 1e-8 * cabs(start[j])) {
                rc = TT_ERR(err, TT_ECONV, "modes %d and %d converge to the same root at %g m/s", i + 1,
                            j + 1, V[0]);
                goto fail;
            }
    free(start);
    free(mrc);
    free(merr);
    start = NULL;
    mrc = NULL;
    merr = NULL;
    /* crossings of Re p = 0, refined by regula falsi (Illinois) in V */
    for (int j = 0; j < n; j++)
        for (int i = 0; i + 1 < nV; i++) {
            double complex pa = w->p[(size_t)j * nV + i], pb = w->p[(size_t)j * nV + i + 1];
            double fa = creal(pa), fb = creal(pb);
            if (!((fa <= 0 && fb > 0) || (fa > 0 && fb <= 0))) continue;
            if (w->npoints >= (int)(sizeof w->pt / sizeof w->pt[0])) break;
            double Va = V[i], Vb = V[i + 1], Vc = Va;
            double complex pc = pa;
            int side = 0, conv = 0;
            for (int it = 0; it < 60; it++) {
                Vc = (fa * Vb - fb * Va) / (fa - fb);
                double complex pg = pa + (pb - pa) * (Vc - Va) / (Vb - Va);
                pc = pg;
                if ((rc = track(S, rho, Va, pa, Vc, &pc, err))) goto fail;
                double fc = creal(pc);
                if (fabs(fc) < 1e-9 * cabs(pc) || Vb - Va < vtol * Vb) { conv = 1; break; }
                if ((fc > 0) == (fb > 0)) {
                    Vb = Vc; pb = pc; fb = fc;
                    if (side == -1) fa *= 0.5;
                    side = -1;
                } else {
                    Va = Vc; pa = pc; fa = fc;
                    if (side == 1) fb *= 0.5;
                    side = 1;
                }
            }
            double om = fabs(cimag(pc));
            w->pt[w->npoints].V = Vc;
            w->pt[w->npoints].f = om / (2 * M_PI);
            w->pt[w->npoints].k = om * bref / Vc;
            w->pt[w->npoints].mode = j;
            w->pt[w->npoints].divergence = om < 1e-3 * S->omega[j];
            w->pt[w->npoints].restab = creal(w->p[(size_t)j * nV + i]) > 0;
            w->pt[w->npoints].converged = conv;
            w->npoints++;
        }
    /* order the points by speed */
    for (int a = 1; a < w->npoints; a++)
        for (int b = a; b > 0 && w->pt[b].V < w->pt[b - 1].V; b--) {
            __typeof__(w->pt[0]) t = w->pt[b];
            w->pt[b] = w->pt[b - 1];
            w->pt[b - 1] = t;
        }
    *out = w;
    return TT_OK;
fail:
    free(start);
    free(mrc);
    free(merr);
    tt_uvlm_sweep_free(w);
    return rc;
}
