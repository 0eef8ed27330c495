/* Stability of the coupled UVLM without the dense eigenproblem of the full
 * aerodynamic state. At CFL 1 the wake is a delay line, so in the z (or
 * Laplace) domain every wake row is the trailing-edge circulation times a
 * known factor; the bound circulation then follows from a Woodbury update
 * of A0^-1 in the trailing-edge strips only, and the flutter equation is
 * an n x n nonlinear eigenproblem in the structural modes, solved by
 * Newton's method (successive linear problems) from the in-vacuo roots. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "uvlm_priv.h"
#include "flutter/flutter.h"

/* The root scale (root_scale): this fraction of the lowest in-vacuo
 * frequency, or TT_UVLM_ROOT_SCALE_NONE [rad/s] without an elastic mode. */
static const double TT_UVLM_ROOT_SCALE = 0.1;
static const double TT_UVLM_ROOT_SCALE_NONE = 1e-3;
/* Newton on the small eigenproblem: at most this many steps; the step h of
 * the forward difference of T' (relative, plus an absolute floor for
 * p = 0), small enough for a fast last step and large enough for the
 * rounding of T; converged when the correction is below TT_UVLM_NEWTON_TOL
 * of the root (near rounding), accepted when it stalls below
 * TT_UVLM_NEWTON_STALL (the square root of rounding, where Newton ends at a
 * double root). */
#define TT_UVLM_NEWTON_MAXIT 60
static const double TT_UVLM_NEWTON_DH = 1e-7;
static const double TT_UVLM_NEWTON_DH0 = 1e-9;
static const double TT_UVLM_NEWTON_TOL = 1e-12;
static const double TT_UVLM_NEWTON_STALL = 1e-7;
/* A root whose imaginary part is below this fraction of it is real (an
 * aperiodic mode): its imaginary part is rounding. */
static const double TT_UVLM_REAL_ROOT = 1e-8;
/* Tracking a root over speed: the end of the interval is reached within
 * TT_UVLM_TRACK_END of it, after at most TT_UVLM_TRACK_MAXSTEPS steps; a
 * step whose root moves by more than TT_UVLM_TRACK_JUMP of its size jumped
 * to another mode and is halved, down to TT_UVLM_TRACK_MINSTEP of the
 * speed, where the mode is lost. */
static const double TT_UVLM_TRACK_END = 1e-12;
#define TT_UVLM_TRACK_MAXSTEPS 200
static const double TT_UVLM_TRACK_JUMP = 0.25;
static const double TT_UVLM_TRACK_MINSTEP = 1e-6;
/* Two modes whose roots at the first speed agree to this are one root:
 * an error (tracking them would report one mode twice). */
static const double TT_UVLM_SAME_ROOT = 1e-8;
#ifdef _OPENMP
#include <omp.h>
#else
static int omp_get_thread_num(void) { return 0; }
#endif

/* Factor of wake row m, and dGamma/dt per unit travel, at s = p/V. */
static void wake_factors(const tt_uvlm_sys *S, double complex s, double complex *c,
                         double complex *dfac)
{
    const tt_uvlm_lattice *lat = S->lat;
    double dx = lat->dxw;
    if (S->opt.convection == TT_UVLM_EXACT) {
        /* row m is the trailing-edge ring convected by m + 1 box chords,
         * so its circulation is the trailing-edge ring's of (m + 1) dx / V
         * ago and the first wake segment carries the vorticity shed over
         * a whole box, as the lattice's quarter-chord rule does on the
         * surface. Timing it from the edge itself ((m + 3/4) dx / V) leaves
         * that segment a quarter short, an error at the last control point
         * that shrinks only as the square root of the box chord
         * (ttail-methods(7), the UVLM's wake). */
        for (int m = 0; m < S->mw; m++) c[m] = cexp(-s * (m + 1.0) * dx);
        *dfac = s;
    } else {
        double complex zi = cexp(-s * dx), f = zi;
        for (int m = 0; m < S->mw; m++) { c[m] = f; f *= zi; }
        *dfac = (S->opt.order == 2 ? 0.5 * (3.0 - 4.0 * zi + zi * zi) : 1.0 - zi) / dx;
    }
}

/* Delay of the trailing edge's displacement at wake vertex row p: the
 * wake's shape is convected with the free stream, one row per step. */
static double complex wake_shape_factor(const tt_uvlm_sys *S, double complex s, int p)
{
    if (S->opt.convection == TT_UVLM_EXACT) return cexp(-s * (double)p * S->lat->dxw);
    return cpow(cexp(-s * S->lat->dxw), p);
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

/* O (2 RN: real, then imaginary parts) += sum over m of c[m] W_m, W_m the
 * m-th block of RN values of W: in tiles of the sums that stay in the L1
 * cache, the wake rows streamed through each tile. Every sum adds its rows
 * in the order m = 0, 1, ..., elementwise (a product, then a sum: no
 * fused multiply-add), so the numbers do not depend on the tiling, the
 * vector width or the clone the processor runs. */
__attribute__((target_clones("avx2", "default")))
static void wake_sum(const double *W, const double complex *c, int mw, size_t RN, double *O)
{
    for (size_t i0 = 0; i0 < RN; i0 += 256) {
        size_t i1 = i0 + 256 < RN ? i0 + 256 : RN;
        double *restrict ore = O, *restrict oim = O + RN;
        for (int m = 0; m < mw; m++) {
            const double *restrict w = W + RN * m;
            double cr = creal(c[m]), ci = cimag(c[m]);
#pragma omp simd
            for (size_t i = i0; i < i1; i++) {
                ore[i] += cr * w[i];
                oim[i] += ci * w[i];
            }
        }
    }
}

int tt_uvlm_transfer(const tt_uvlm_sys *S, double complex sv, double complex sigma, tt_cmat *H,
                     tt_err *err)
{
    int n = S->n, N = S->N, mw = S->mw, R = N + 2 * n, rc = TT_OK;
    double complex *c = malloc(sizeof *c * (size_t)mw), dfac, *wm = NULL;
    tt_cmat *HN = tt_cmat_alloc(N, N), *Z = tt_cmat_alloc(N, 2 * n);
    size_t RN = (size_t)R * N;
    double *O = calloc(2 * RN, sizeof *O);
    if (!c || !HN || !Z || !O) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    if (isnan(creal(sigma))) sigma = sv;
    wake_factors(S, sv, c, &dfac);
    /* sum over the wake rows in real arithmetic: column m*N + t of WR is
     * entry t*R + row of its m-th block of R N values (a matrix-vector
     * product written out: BLAS would pack the whole matrix for two columns) */
    /* in tiles of the sums that stay in the L1 cache, the wake rows
     * streamed through each tile: every sum still adds its rows in the
     * order m = 0, 1, ... (the same numbers as the untiled loop) */
    wake_sum(S->WR->a, c, mw, RN, O);
#define WSUM(row, t) (O[(size_t)(t) * R + (row)] + I * O[RN + (size_t)(t) * R + (row)])
    for (int tc = 0; tc < N; tc++)
        for (int t = 0; t < N; t++) TT_AT(HN, t, tc) = (t == tc) + WSUM(t, tc);
    for (int q = 0; q < 2 * n; q++)
        for (int t = 0; t < N; t++) TT_AT(Z, t, q) = TT_AT(S->SX, t, q);
    if (S->nwm) {
        /* the convected wake's shape: node i moved by the trailing edge's
         * displacement of wrow[i] rows ago adds to the Bz part */
        wm = calloc(3 * (size_t)n * n + 1, sizeof *wm);
        if (!wm) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
        for (int i = 0; i < S->nwm; i++) {
            double complex d = wake_shape_factor(S, sv, S->wrow[i]);
            for (int k = 0; k < n; k++) {
                int col = i * n + k;
                for (int t = 0; t < N; t++) TT_AT(Z, t, k) += d * TT_AT(S->DR, t, col);
                for (int j = 0; j < 2 * n; j++) wm[(size_t)k * 2 * n + j] += d * TT_AT(S->DR, N + j, col);
                for (int j = 0; j < n; j++) wm[(size_t)2 * n * n + (size_t)k * n + j] += d * TT_AT(S->Ez, j, col);
            }
        }
    }
    if ((rc = small_csolve(HN, Z, err))) goto done;
    for (int j = 0; j < n; j++)
        for (int k = 0; k < n; k++) {
            double complex hz = 0, hv = 0;
            for (int part = 0; part < 2; part++) {
                int q = part * n + k;
                /* -(Fg X - Fg Y z) - dfac (Fd X - Fd Y z) - Fw z */
                double complex fg = TT_AT(S->FgX, j, q), fd = TT_AT(S->FdX, j, q);
                if (wm && part == 0) {
                    fg += wm[(size_t)k * 2 * n + j];
                    fd += wm[(size_t)k * 2 * n + n + j];
                }
                for (int t = 0; t < N; t++) {
                    double complex z = TT_AT(Z, t, q);
                    fg -= WSUM(N + j, t) * z;
                    fd -= WSUM(N + n + j, t) * z;
                }
                double complex h = -(fg + dfac * fd);
                if (part == 0) hz = h; else hv = h;
            }
            if (wm) hz += wm[(size_t)2 * n * n + (size_t)k * n + j];
            TT_AT(H, j, k) = hz + TT_AT(S->Fz, j, k) + sigma * (hv + TT_AT(S->Fv, j, k));
        }
#undef WSUM
done:
    free(c);
    free(wm);
    free(O);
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
/* A scale of the roots below which |p| is no longer the measure of a
 * change: a tenth (TT_UVLM_ROOT_SCALE) of the lowest in-vacuo frequency. An aperiodic root that
 * crosses p = 0 (divergence) is followed through it with this floor. */
static double root_scale(const tt_uvlm_sys *S)
{
    double w = INFINITY;
    for (int j = 0; j < S->n; j++)
        if (S->omega[j] > 0) w = fmin(w, S->omega[j]);
    return isfinite(w) ? TT_UVLM_ROOT_SCALE * w : TT_UVLM_ROOT_SCALE_NONE;
}

static int root_newton(const tt_uvlm_sys *S, double V, double rho, double lam, double complex *p,
                       tt_err *err)
{
    int n = S->n, rc = TT_OK;
    tt_cmat *T = tt_cmat_alloc(n, n), *Tp = tt_cmat_alloc(n, n);
    double complex *al = malloc(sizeof *al * (size_t)n), *be = malloc(sizeof *be * (size_t)n);
    if (!T || !Tp || !al || !be) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    double complex z = *p;
    double last = INFINITY, scale = root_scale(S);
    int it;
    for (it = 0; it < TT_UVLM_NEWTON_MAXIT; it++) {
        /* T' by a forward difference: its O(h) error slows only the last
         * Newton step, the root is where T itself is singular */
        double h = TT_UVLM_NEWTON_DH * cabs(z) + TT_UVLM_NEWTON_DH0;
        if ((rc = flutter_matrix_scaled(S, V, rho, lam, z, T, err)) ||
            (rc = flutter_matrix_scaled(S, V, rho, lam, z + h, Tp, err)))
            goto done;
        for (int q = 0; q < n * n; q++) Tp->a[q] = (Tp->a[q] - T->a[q]) / h;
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
        last = best;
        if (best < TT_UVLM_NEWTON_TOL * fmax(cabs(z), scale)) break;
    }
    /* next to a double root (a complex pair meeting on the real axis)
     * Newton converges only linearly and stalls near the square root of
     * the rounding error: accept what it reaches there */
    if (it == TT_UVLM_NEWTON_MAXIT && !(last < TT_UVLM_NEWTON_STALL * fmax(cabs(z), scale)))
        rc = TT_ERR(err, TT_ECONV, "root at V = %g m/s did not converge", V);
    if (cimag(z) < 0) z = conj(z);
    /* an aperiodic root: its imaginary part is rounding */
    if (cimag(z) < TT_UVLM_REAL_ROOT * fmax(cabs(z), scale)) z = creal(z);
    *p = z;
done:
    tt_cmat_free(T);
    tt_cmat_free(Tp);
    free(al);
    free(be);
    return rc;
}

int tt_uvlm_root(const tt_uvlm_sys *S, double V, double rho, double complex *p, tt_err *err)
{
    return root_newton(S, V, rho, 1.0, p, err);
}

/* Continue the root of one mode from (V0, p0) to V1, halving the step
 * when Newton fails or jumps. */
static int track(const tt_uvlm_sys *S, double rho, double V0, double complex p0, double V1,
                 double complex *p1, double complex *slope, tt_err *err)
{
    double Va = V0, step = V1 - V0, scale = root_scale(S);
    double complex pa = p0, dp = slope ? *slope : 0;
    int guard = 0;
    while (Va < V1 - TT_UVLM_TRACK_END * V1 && guard++ < TT_UVLM_TRACK_MAXSTEPS) {
        double Vb = fmin(V1, Va + step);
        /* Newton starts from the root extrapolated along the curve's slope */
        double complex pb = pa + dp * (Vb - Va);
        tt_err e2;
        tt_err_clear(&e2);
        int rc = tt_uvlm_root(S, Vb, rho, &pb, &e2);
        if (rc == TT_EINTR || rc == TT_ENOMEM) { *err = e2; return rc; }
        if (rc || cabs(pb - pa) > TT_UVLM_TRACK_JUMP * fmax(cabs(pa), scale)) {
            step *= 0.5;
            if (step < TT_UVLM_TRACK_MINSTEP * V1) {
                *err = e2;
                if (!rc) TT_ERR(err, TT_ECONV, "mode lost at %g m/s", Vb);
                return err->code;
            }
            continue;
        }
        dp = (pb - pa) / (Vb - Va);
        Va = Vb;
        pa = pb;
        step *= 1.5;
        TT_CHECK_INTERRUPT(err);
    }
    *p1 = pa;
    if (slope) *slope = dp;
    return TT_OK;
}

/* The in-vacuo root of mode j at the first speed of the sweep. */
static double complex invacuo_root(const tt_uvlm_sys *S, int j, double V0)
{
    double om = S->omega[j], ze = S->damp[j];
    if (S->opt.convection == TT_UVLM_DISCRETE) {
        double dt = S->lat->dxw / V0;
        return I * 2.0 / dt * atan(om * dt / 2) - ze * om;
    }
    return -ze * om + I * om * sqrt(fmax(0, 1 - ze * ze));
}

/* A root that cannot be followed: TT_ECONV or TT_ESING, kept as a gap in
 * the curve rather than as the end of the sweep. */
static int lost_root(int rc) { return rc == TT_ECONV || rc == TT_ESING; }

/* Follow mode j from its in-vacuo root through the speeds into curve c;
 * start is the root at the first speed. Where the root is lost the rest
 * of the curve is NaN and *lost counts those entries. */
static int sweep_mode(const tt_uvlm_sys *S, int j, const double *V, int nV, double rho,
                      tt_flutter_curve *c, double complex *start, int *lost, int *done,
                      tt_err *err)
{
    /* start from the in-vacuo root at the first speed: a much lower speed
     * would put the high modes at reduced frequencies the wake rows cannot
     * resolve */
    double complex p = invacuo_root(S, j, V[0]);
    int rc = TT_OK, i = 0;
    /* switch the aerodynamics on gradually at the first speed, so every
     * root is followed continuously from its in-vacuo value */
    for (int step = 1; step <= 4 && !rc; step++) rc = root_newton(S, V[0], rho, step / 4.0, &p, err);
    *start = rc ? NAN : p;
    double Vp = V[0];
    double complex slope = 0;
    for (; i < nV && !rc; i++) {
        rc = track(S, rho, Vp, p, V[i], &p, &slope, err);
        if (rc) break;
        c->p[i] = p;
        Vp = V[i];
#pragma omp atomic
        (*done)++;
        if (omp_get_thread_num() == 0) tt_progress_report(&S->opt.progress, "UVLM speeds", *done, S->n * nV);
    }
    if (!rc || !lost_root(rc)) return rc;
    *lost = nV - i;
    for (; i < nV; i++) c->p[i] = NAN;
    tt_err_clear(err);
    return TT_OK;
}

/* Every mode is tracked on its own, so the modes run in parallel; the
 * per-mode errors are collected and the first one reported. */
static int sweep_modes(const tt_uvlm_sys *S, const double *V, int nV, double rho,
                       tt_flutter_result *r, tt_err *err)
{
    int n = S->n, rc = TT_OK, done = 0;
    double complex *start = malloc(sizeof *start * (size_t)n);
    int *mrc = calloc((size_t)n, sizeof *mrc), *lost = calloc((size_t)n, sizeof *lost);
    tt_err *merr = calloc((size_t)n, sizeof *merr);
    if (!start || !mrc || !merr || !lost) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
#pragma omp parallel for schedule(dynamic, 1)
    for (int j = 0; j < n; j++)
        mrc[j] = sweep_mode(S, j, V, nV, rho, &r->curves[j], &start[j], &lost[j], &done, &merr[j]);
    for (int j = 0; j < n && !rc; j++)
        if (mrc[j]) { rc = mrc[j]; *err = merr[j]; }
    for (int j = 0; j < n; j++) r->nonconverged += lost[j];
    for (int j = 0; j < n && !rc; j++)
        for (int i = 0; i < j && !rc; i++)
            if (cabs(start[i] - start[j]) < TT_UVLM_SAME_ROOT * cabs(start[j]))
                rc = TT_ERR(err, TT_ECONV, "modes %d and %d converge to the same root at %g m/s", i + 1,
                            j + 1, V[0]);
done:
    free(start);
    free(mrc);
    free(lost);
    free(merr);
    return rc;
}

static void fill_curves(tt_flutter_result *r, const double *V, double bref)
{
    for (int j = 0; j < r->nmodes; j++) {
        tt_flutter_curve *c = &r->curves[j];
        for (int i = 0; i < r->nV; i++) {
            c->V[i] = V[i];
            c->g[i] = tt_flutter_root_damping(c->p[i], V[i], bref);
            c->f[i] = fabs(cimag(c->p[i])) / (2 * M_PI);
            c->k[i] = fabs(cimag(c->p[i])) * bref / V[i];
        }
    }
}

/* The refinement of a crossing in speed: each trial speed is reached by
 * tracking the root up from the lower end. */
typedef struct ubracket {
    const tt_uvlm_sys *S;
    double rho, bref;
    double Va, Vt;              /* lower end, last trial */
    double complex pa, pt;
} ubracket;

static int ubracket_solve(void *ctx, double V, double t, double *g, double *Vout, tt_err *err)
{
    ubracket *br = ctx;
    (void)t;
    int rc = track(br->S, br->rho, br->Va, br->pa, V, &br->pt, NULL, err);
    if (rc) return rc;
    br->Vt = V;
    *g = tt_flutter_root_damping(br->pt, V, br->bref);
    *Vout = V;
    return TT_OK;
}

static void ubracket_keep(void *ctx, int end)
{
    ubracket *br = ctx;
    if (end == 0) { br->Va = br->Vt; br->pa = br->pt; }
}

/* Refine the crossing of mode j between speeds i and i+1 and record it. */
static int refine(const tt_uvlm_sys *S, double rho, double vtol, tt_flutter_result *r, int j, int i,
                  tt_err *err)
{
    const tt_flutter_curve *c = &r->curves[j];
    ubracket br = { .S = S, .rho = rho, .bref = r->bref, .Va = c->V[i], .pa = c->p[i] };
    tt_flutter_refine rf = { ubracket_solve, ubracket_keep, &br, vtol };
    tt_flutter_end a = { c->V[i], c->g[i], c->V[i] }, b = { c->V[i + 1], c->g[i + 1], c->V[i + 1] };
    double Vs;
    int conv, rc = tt_flutter_refine_root(&rf, a, b, &Vs, &conv, err);
    if (lost_root(rc)) {
        /* the root was lost inside the bracket: the crossing interpolated
         * between its ends, flagged as not converged */
        double t = c->g[i] / (c->g[i] - c->g[i + 1]);
        tt_err_clear(err);
        r->nonconverged++;
        br.pt = c->p[i] + t * (c->p[i + 1] - c->p[i]);
        Vs = c->V[i] + t * (c->V[i + 1] - c->V[i]);
        conv = 0;
    } else if (rc) return rc;
    double om = fabs(cimag(br.pt));
    tt_flutter_point pt = {
        .speed = Vs, .frequency = om / (2 * M_PI), .k = om * r->bref / Vs, .mode = j,
        .kind = tt_flutter_is_divergence(br.pt, S->omega[j]) ? TT_POINT_DIVERGENCE : TT_POINT_FLUTTER,
        .restabilising = c->g[i] >= 0 && c->g[i + 1] < 0, .converged = conv,
    };
    return tt_flutter_result_add_point(r, &pt, err);
}

/* The points in the order of speed (the modes are refined one by one). */
static void sort_points(tt_flutter_result *r)
{
    for (int a = 1; a < r->npoints; a++)
        for (int b = a; b > 0 && r->points[b].speed < r->points[b - 1].speed; b--) {
            tt_flutter_point t = r->points[b];
            r->points[b] = r->points[b - 1];
            r->points[b - 1] = t;
        }
}

int tt_uvlm_flutter(const tt_uvlm_sys *S, const double *V, int nV, double rho, double bref,
                    double vtol, tt_flutter_result **out, tt_err *err)
{
    *out = NULL;
    for (int i = 0; i < nV; i++)
        if (!(V[i] > 0) || (i && V[i] <= V[i - 1]))
            return TT_ERR(err, TT_EINVAL, "speeds must be positive and increasing");
    if (nV < 1) return TT_ERR(err, TT_EINVAL, "empty speed list");
    tt_flutter_result *r = tt_flutter_result_alloc(S->n, nV);
    if (!r) return TT_ERR(err, TT_ENOMEM, "out of memory");
    snprintf(r->method, sizeof r->method, "uvlm");
    snprintf(r->solver, sizeof r->solver, "%s", tt_flutter_solver_name(TT_SOLVER_EIG));
    r->rho = rho;
    r->bref = bref;
    int rc = sweep_modes(S, V, nV, rho, r, err);
    if (!rc) fill_curves(r, V, bref);
    /* crossings of zero damping, refined in speed */
    for (int j = 0; j < r->nmodes && !rc; j++)
        for (int i = 0; i + 1 < nV && !rc; i++)
            if (tt_flutter_crosses(r->curves[j].g[i], r->curves[j].g[i + 1]))
                rc = refine(S, rho, vtol, r, j, i, err);
    if (rc) { tt_flutter_result_free(r); return rc; }
    sort_points(r);
    *out = r;
    return TT_OK;
}
