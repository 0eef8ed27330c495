/* Flutter results, modal damping, the solver workspace and the entry point
 * that validates a modal system and dispatches to the sweeps. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "flutter_priv.h"

/* Defaults of the options vtol (relative speed tolerance of a refined
 * flutter point: 0.01 m/s at 100 m/s, far below a model's uncertainty) and
 * ktol (the relative change of k at which the p-k iteration has converged:
 * three orders below vtol, so that it does not limit a refined point). */
#define TT_FLUTTER_VTOL 1e-4
#define TT_FLUTTER_KTOL 1e-7
/* omega^2 of M^-1 K below this fraction of the largest is a rigid-body
 * mode: zero to the rounding of the eigensolver (ttail-methods(7) 6.1). */
static const double TT_FLUTTER_RIGID = 1e-9;
/* The lowest k a solver uses when no k of the table is positive or when Q
 * is a function: above 0, where p-k's k = Im(p) b / V would stall a rigid mode,
 * and below any flutter frequency of interest. */
static const double TT_FLUTTER_KFLOOR_TABLE = 1e-4;
static const double TT_FLUTTER_KFLOOR_FN = 1e-5;
/* dQ/dk by central differences of step TT_FLUTTER_DK k, but not less than
 * TT_FLUTTER_DK TT_FLUTTER_DK_MIN: a step in the splines' smooth range
 * that leaves the truncation (1e-8) above the interpolation's rounding. */
static const double TT_FLUTTER_DK = 1e-4;
static const double TT_FLUTTER_DK_MIN = 0.01;
/* A divergence root q of K x = q Re Q(0) x is real when its imaginary
 * part is below this fraction of it: rounding of the generalised
 * eigensolver, far below any oscillatory root. */
static const double TT_FLUTTER_REAL_EIG = 1e-8;

tt_flutter_result *tt_flutter_result_alloc(int nmodes, int nV)
{
    if (nmodes < 0 || nV < 0) return NULL;
    tt_flutter_result *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->nmodes = nmodes;
    r->nV = nV;
    r->kmesh = r->ktable = INFINITY;
    r->bpw = TT_FLUTTER_BOXES_PER_WAVELENGTH;
    r->curves = calloc(nmodes > 0 ? (size_t)nmodes : 1, sizeof *r->curves);
    if (!r->curves) { free(r); return NULL; }
    size_t m = nV > 0 ? (size_t)nV : 1;
    for (int i = 0; i < nmodes; i++) {
        tt_flutter_curve *c = &r->curves[i];
        c->V = calloc(m, sizeof *c->V);
        c->g = calloc(m, sizeof *c->g);
        c->f = calloc(m, sizeof *c->f);
        c->k = calloc(m, sizeof *c->k);
        c->p = calloc(m, sizeof *c->p);
        if (!c->V || !c->g || !c->f || !c->k || !c->p) {
            tt_flutter_result_free(r);
            return NULL;
        }
    }
    return r;
}

void tt_flutter_result_free(tt_flutter_result *r)
{
    if (!r) return;
    for (int i = 0; i < r->nmodes && r->curves; i++) {
        tt_flutter_curve *c = &r->curves[i];
        free(c->V); free(c->g); free(c->f); free(c->k); free(c->p); free(c->vec);
    }
    free(r->rho_pt);
    free(r->curves);
    free(r->points);
    free(r);
}

int tt_flutter_result_add_point(tt_flutter_result *r, const tt_flutter_point *pt, tt_err *err)
{
    tt_flutter_point *p = realloc(r->points, (size_t)(r->npoints + 1) * sizeof *p);
    if (!p) return TT_ERR(err, TT_ENOMEM, "out of memory");
    r->points = p;
    r->points[r->npoints++] = *pt;
    return TT_OK;
}

int tt_flutter_result_keep_vectors(tt_flutter_result *r, int nvec, tt_err *err)
{
    size_t m = r->nV > 0 ? (size_t)r->nV : 1;
    for (int i = 0; i < r->nmodes; i++) {
        tt_flutter_curve *c = &r->curves[i];
        free(c->vec);
        c->vec = calloc(m * (size_t)nvec, sizeof *c->vec);
        if (!c->vec) return TT_ERR(err, TT_ENOMEM, "out of memory");
        c->nvec = nvec;
    }
    return TT_OK;
}

const tt_flutter_solver_spec tt_flutter_solvers[TT_SOLVER_COUNT] = {
    [TT_SOLVER_PK] = { "pk", "p-k (Nastran, split Q)", 1, 0, "PK" },
    [TT_SOLVER_PKB] = { "pkb", "British p-k", 1, 0, NULL },
    [TT_SOLVER_K] = { "k", "k method (V-g)", 1, 1, "K" },
    [TT_SOLVER_KE] = { "ke", "Nastran KE", 1, 1, "KE" },
    [TT_SOLVER_G] = { "g", "g method", 1, 0, NULL },
    [TT_SOLVER_EIG] = { "eig", "eigenvalues of the state-space system (the solver for uvlm)", 0, 0, NULL },
    [TT_SOLVER_PKNL] = { "pknl", "Nastran PKNL: p-k at paired (rho, V) points", 1, 0, "PKNL" } };

int tt_flutter_solver_from_name(const char *name)
{
    for (int i = 0; i < TT_SOLVER_COUNT; i++)
        if (strcmp(name, tt_flutter_solvers[i].name) == 0) return i;
    return -1;
}

const char *tt_flutter_solver_name(int solver)
{
    return solver >= 0 && solver < TT_SOLVER_COUNT ? tt_flutter_solvers[solver].name : "?";
}

int tt_flutter_solver_is_ksweep(int solver)
{
    return solver >= 0 && solver < TT_SOLVER_COUNT && tt_flutter_solvers[solver].ksweep;
}

void tt_flutter_opts_init(tt_flutter_opts *o)
{
    memset(o, 0, sizeof *o);
    o->solver = TT_SOLVER_PK;
    o->nksweep = 200;
    o->vtol = TT_FLUTTER_VTOL;
    o->ktol = TT_FLUTTER_KTOL;
    o->maxit = 60;
}

/* ---- modal damping ---- */

double tt_flutter_damping_zeta(const tt_flutter_damping *d, int i, double omega)
{
    if (d->kind == TT_DAMP_RAYLEIGH) return omega > 0 ? d->alpha / (2 * omega) + d->beta * omega / 2 : 0;
    if (d->kind == TT_DAMP_NONE || d->nval < 1) return 0;
    double v = d->val[i < d->nval ? i : d->nval - 1];
    return d->kind == TT_DAMP_G ? v / 2 : v;
}

int tt_flutter_damping_apply(const tt_flutter_damping *d, const tt_mat *M, const tt_mat *K,
                             tt_mat **C, tt_mat **KI, tt_err *err)
{
    if (d->kind == TT_DAMP_NONE) return TT_OK;
    int n = M->rows;
    tt_mat **D = d->structural ? KI : C;
    if (!*D && !(*D = tt_mat_alloc(n, n))) return TT_ERR(err, TT_ENOMEM, "out of memory");
    if (d->kind == TT_DAMP_RAYLEIGH && !d->structural) {
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                TT_AT(*D, i, j) += d->alpha * TT_AT(M, i, j) + d->beta * TT_AT(K, i, j);
        return TT_OK;
    }
    for (int i = 0; i < n; i++) {
        double m = TT_AT(M, i, i), kk = TT_AT(K, i, i);
        if (!(m > 0) || kk < 0)
            return TT_ERR(err, TT_EINVAL, "damping of mode %d: M_ii = %g, K_ii = %g", i + 1, m, kk);
        if (d->kind != TT_DAMP_RAYLEIGH && d->nval < 1) return TT_ERR(err, TT_EINVAL, "no damping values");
        double w = sqrt(kk / m), zeta = tt_flutter_damping_zeta(d, i, w);
        /* viscous 2 zeta omega m; structural g k with g = 2 zeta (equal at resonance) */
        TT_AT(*D, i, i) += d->structural ? 2 * zeta * kk : 2 * zeta * w * m;
    }
    return TT_OK;
}

/* ---- workspace ---- */

void tt_flutter_ws_free(tt_flutter_ws *w)
{
    tt_cmat_free(w->Q); tt_cmat_free(w->dQ); tt_cmat_free(w->Qh);
    tt_mat_free(w->Minv); tt_mat_free(w->Ceq); tt_mat_free(w->A);
    tt_cmat_free(w->Ac); tt_cmat_free(w->Bc); tt_cmat_free(w->X);
    free(w->w); free(w->wb); free(w->omega0); free(w->phi0);
    free(w->cand); free(w->cvec); free(w->cspeed); free(w->cg);
    memset(w, 0, sizeof *w);
}

/* In-vacuo modes of M^-1 K: reference shapes and starting frequencies. */
static int invacuo(tt_flutter_ws *w, tt_err *err)
{
    int n = w->n;
    tt_mat *A = tt_mat_alloc(n, n);
    tt_cmat *V = tt_cmat_alloc(n, n);
    double complex *ev = malloc((size_t)n * sizeof *ev);
    int *ord = malloc((size_t)n * sizeof *ord);
    int rc = TT_OK;
    if (!A || !V || !ev || !ord) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto out; }
    tt_linalg_gemm('N', 'N', 1, w->Minv, w->sys->K, 0, A);
    if ((rc = tt_linalg_eig(A, ev, V, err))) goto out;
    for (int i = 0; i < n; i++) {
        int j = i;
        while (j > 0 && creal(ev[ord[j - 1]]) > creal(ev[i])) { ord[j] = ord[j - 1]; j--; }
        ord[j] = i;
    }
    /* rigid-body modes (a free-free model): omega^2 zero to rounding
     * (ttail-methods(7) 6.1) */
    double lmax = creal(ev[ord[n - 1]]);
    for (int i = 0; i < n; i++) {
        double l = creal(ev[ord[i]]);
        if (fabs(l) <= TT_FLUTTER_RIGID * lmax) l = 0;
        if (!(l >= 0) || (l == 0 && i == n - 1)) {
            rc = TT_ERR(err, TT_EINVAL, "in-vacuo mode %d has omega^2 = %g (K must be positive definite)",
                        i + 1, l);
            goto out;
        }
        w->omega0[i] = sqrt(l);
        if (l == 0) w->nrigid = i + 1;
        for (int r = 0; r < n; r++) w->phi0[r + (size_t)i * n] = TT_AT(V, r, ord[i]);
    }
out:
    tt_mat_free(A); tt_cmat_free(V); free(ev); free(ord);
    return rc;
}

int tt_flutter_ws_init(tt_flutter_ws *w, const tt_flutter_sys *sys, const tt_flutter_opts *o, tt_err *err)
{
    memset(w, 0, sizeof *w);
    int n = sys->n, n2 = 2 * n;
    w->sys = sys;
    w->o = o;
    w->n = n;
    w->Q = tt_cmat_alloc(n, n);
    w->dQ = tt_cmat_alloc(n, n);
    w->Qh = tt_cmat_alloc(n, n);
    w->Minv = tt_mat_copy(sys->M);
    w->A = tt_mat_alloc(n2, n2);
    w->Ac = tt_cmat_alloc(n2, n2);
    w->Bc = tt_cmat_alloc(n2, n2);
    w->X = tt_cmat_alloc(n2, n2);
    w->w = malloc((size_t)n2 * sizeof *w->w);
    w->wb = malloc((size_t)n2 * sizeof *w->wb);
    w->omega0 = malloc((size_t)n * sizeof *w->omega0);
    w->phi0 = malloc((size_t)n * n * sizeof *w->phi0);
    w->cand = malloc((size_t)n2 * sizeof *w->cand);
    w->cvec = malloc((size_t)n2 * n * sizeof *w->cvec);
    w->cspeed = malloc((size_t)n2 * sizeof *w->cspeed);
    w->cg = malloc((size_t)n2 * sizeof *w->cg);
    if (!w->Q || !w->dQ || !w->Qh || !w->Minv || !w->A || !w->Ac || !w->Bc || !w->X || !w->w
        || !w->wb || !w->omega0 || !w->phi0 || !w->cand || !w->cvec || !w->cspeed || !w->cg) {
        tt_flutter_ws_free(w);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    if (tt_linalg_inv(w->Minv, err)) {
        tt_flutter_ws_free(w);
        return TT_ERR(err, TT_EINVAL, "the mass matrix M is singular");
    }
    if (invacuo(w, err)) { tt_flutter_ws_free(w); return err->code; }
    if (sys->tab) {
        w->kmin = sys->tab->k[0];
        w->kmax = sys->tab->k[sys->tab->nk - 1];
        w->kfloor = TT_FLUTTER_KFLOOR_TABLE;
        for (int i = 0; i < sys->tab->nk; i++)
            if (sys->tab->k[i] > 0) { w->kfloor = sys->tab->k[i]; break; }
    } else {
        w->kmin = o->klo;
        w->kmax = o->khi;
        w->kfloor = TT_FLUTTER_KFLOOR_FN;
    }
    /* K, KE take damping as complex stiffness: the viscous matrix becomes
     * C_ij sqrt(omega_i omega_j), exact for modal damping at resonance */
    if (tt_flutter_solver_is_ksweep(o->solver) && sys->C) {
        if (!(w->Ceq = tt_mat_alloc(n, n))) { tt_flutter_ws_free(w); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double wi = sqrt(fabs(TT_AT(sys->K, i, i) / TT_AT(sys->M, i, i)));
                double wj = sqrt(fabs(TT_AT(sys->K, j, j) / TT_AT(sys->M, j, j)));
                TT_AT(w->Ceq, i, j) = TT_AT(sys->C, i, j) * sqrt(wi * wj);
            }
    }
    return TT_OK;
}

static int gaf_fn(tt_flutter_ws *w, double k, tt_cmat *Q, tt_err *err)
{
    int rc = w->sys->fn(w->sys->ctx, k, Q, err);
    if (rc) return rc;
    if (Q->rows != w->n || Q->cols != w->n)
        return TT_ERR(err, TT_EINVAL, "Q(%g) is %dx%d, expected %dx%d", k, Q->rows, Q->cols, w->n, w->n);
    return TT_OK;
}

int tt_flutter_ws_gaf(tt_flutter_ws *w, double k, int deriv, tt_err *err)
{
    if (w->sys->tab) {
        tt_qtab_eval(w->sys->tab, k, w->Q, deriv ? w->dQ : NULL);
        return TT_OK;
    }
    int rc = gaf_fn(w, k, w->Q, err);
    if (rc || !deriv) return rc;
    /* central difference, one-sided at k = 0 */
    double h = TT_FLUTTER_DK * (k > TT_FLUTTER_DK_MIN ? k : TT_FLUTTER_DK_MIN);
    double k0 = k - h > 0 ? k - h : k;
    if ((rc = gaf_fn(w, k + h, w->dQ, err)) || (rc = gaf_fn(w, k0, w->Qh, err))) return rc;
    int nn = w->n * w->n;
    for (int e = 0; e < nn; e++) w->dQ->a[e] = (w->dQ->a[e] - w->Qh->a[e]) / (k + h - k0);
    return TT_OK;
}

/* ---- static divergence ---- */

/* The solvers that keep Q whole (British p-k, g) or sweep k (K, KE) do not
 * follow the aperiodic roots, so their divergence speeds come from the
 * static problem K v = q Q_R(0) v: V_D = sqrt(2 q / rho) for every real
 * positive q, reported on the tracked mode whose shape is closest. */
static int static_divergence(tt_flutter_ws *w, tt_flutter_result *r, tt_err *err)
{
    const tt_flutter_sys *s = w->sys;
    int n = w->n, rc;
    double lo = INFINITY, hi = 0;
    for (int j = 0; j < r->nmodes; j++)
        for (int i = 0; i < r->nV; i++)
            if (isfinite(r->curves[j].V[i])) {
                lo = fmin(lo, r->curves[j].V[i]);
                hi = fmax(hi, r->curves[j].V[i]);
            }
    if (w->o->nV > 0) { lo = w->o->V[0]; hi = w->o->V[w->o->nV - 1]; }
    if ((rc = tt_flutter_ws_gaf(w, 0, 0, err))) return rc;
    tt_cmat *A = tt_cmat_alloc(n, n), *B = tt_cmat_alloc(n, n), *X = tt_cmat_alloc(n, n);
    double complex *al = malloc((size_t)2 * n * sizeof *al), *be = al ? al + n : NULL;
    if (!A || !B || !X || !al) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto out; }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            TT_AT(A, i, j) = TT_AT(s->K, i, j);
            TT_AT(B, i, j) = creal(TT_AT(w->Q, i, j));
        }
    if ((rc = tt_linalg_cggev(A, B, al, be, X, err))) goto out;
    for (int c = 0; c < n; c++) {
        if (cabs(be[c]) == 0) continue;
        double complex q = al[c] / be[c];
        if (!(creal(q) > 0) || fabs(cimag(q)) > TT_FLUTTER_REAL_EIG * cabs(q)) continue;
        double Vd = sqrt(2 * creal(q) / s->rho);
        if (!(Vd >= lo && Vd <= hi)) continue;
        int best = 0, bi = 0;
        double bm = -1, bd = INFINITY;
        for (int j = 0; j < r->nmodes; j++)
            for (int i = 0; i < r->nV; i++) {
                double d = fabs(r->curves[j].V[i] - Vd);
                if (j == 0 && d < bd) { bd = d; bi = i; }
            }
        for (int j = 0; j < r->nmodes; j++) {
            double mac = tt_track_mac(r->curves[j].vec + (size_t)bi * n, X->a + (size_t)c * n, n);
            if (mac > bm) { bm = mac; best = j; }
        }
        tt_flutter_point pt = { .speed = Vd, .mode = best, .kind = TT_POINT_DIVERGENCE, .converged = 1 };
        if ((rc = tt_flutter_result_add_point(r, &pt, err))) goto out;
    }
out:
    tt_cmat_free(A); tt_cmat_free(B); tt_cmat_free(X); free(al);
    return rc;
}

/* ---- entry point ---- */

static int check_square(const tt_mat *A, int n, const char *name, tt_err *err)
{
    if (A && (A->rows != n || A->cols != n))
        return TT_ERR(err, TT_EINVAL, "%s is %dx%d, expected %dx%d like M", name, A->rows, A->cols, n, n);
    return TT_OK;
}

int tt_flutter_solve(const tt_flutter_sys *sys, const tt_flutter_opts *o,
                     tt_flutter_result **out, tt_err *err)
{
    *out = NULL;
    if (!sys->M || !sys->K) return TT_ERR(err, TT_EINVAL, "M and K are required");
    int n = sys->n;
    if (n < 1 || sys->M->rows != n || sys->M->cols != n)
        return TT_ERR(err, TT_EINVAL, "M must be square (got %dx%d)", sys->M->rows, sys->M->cols);
    if (check_square(sys->K, n, "K", err) || check_square(sys->C, n, "C", err)
        || check_square(sys->KI, n, "structural damping", err))
        return err->code;
    /* neutral words: the binding checks its options first and names them */
    if (!(sys->rho > 0)) return TT_ERR(err, TT_EINVAL, "the air density must be positive (got %g)", sys->rho);
    if (!(sys->bref > 0))
        return TT_ERR(err, TT_EINVAL, "the reference semi-chord must be positive (got %g)", sys->bref);
    if (!sys->tab && !sys->fn)
        return TT_ERR(err, TT_EINVAL, "the aerodynamic forces Q(k) are required (a table or a function)");
    if (sys->tab && sys->tab->n != n)
        return TT_ERR(err, TT_EINVAL, "Q is %dx%d, expected %dx%d", sys->tab->n, sys->tab->n, n, n);
    int pknl = o->solver == TT_SOLVER_PKNL;
    if (o->solver < 0 || o->solver >= TT_SOLVER_COUNT || !tt_flutter_solvers[o->solver].qtable)
        return TT_ERR(err, TT_EINVAL, "unknown solver %d", o->solver);
    int ksw = tt_flutter_solver_is_ksweep(o->solver);
    if (!ksw && o->nV < 1) return TT_ERR(err, TT_EINVAL, "the speed list is empty");
    if (pknl && !o->rho_pt) return TT_ERR(err, TT_EINVAL, "PKNL needs the density of every point");
    double vlow = o->nV > 0 ? o->V[0] : 0;
    for (int i = 0; i < o->nV; i++) {
        if (!(o->V[i] > 0) || !isfinite(o->V[i]))
            return TT_ERR(err, TT_EINVAL, "speed %d is %g: speeds must be positive", i + 1, o->V[i]);
        if (pknl && !(o->rho_pt[i] > 0 && isfinite(o->rho_pt[i])))
            return TT_ERR(err, TT_EINVAL, "density %d is %g: densities must be positive", i + 1, o->rho_pt[i]);
        vlow = fmin(vlow, o->V[i]);
        /* PKNL's points are paired with their densities, in any order */
        if (i > 0 && !pknl && !(o->V[i] > o->V[i - 1]))
            return TT_ERR(err, TT_EINVAL, "the speeds must be increasing (%g after %g)", o->V[i],
                          o->V[i - 1]);
    }
    if (ksw && o->nksweep < 2)
        return TT_ERR(err, TT_EINVAL, "the k sweep needs at least 2 reduced frequencies");
    if (ksw && !sys->tab && !(o->khi > o->klo && o->klo >= 0))
        return TT_ERR(err, TT_EINVAL, "K and KE with a Q function need a reduced-frequency range (kref)");

    tt_flutter_ws w;
    if (tt_flutter_ws_init(&w, sys, o, err)) return err->code;
    if (!ksw && o->kceiling > 0
        && tt_flutter_check_low_speed(w.omega0, n, sys->bref, vlow, o->kceiling, err)) {
        tt_flutter_ws_free(&w);
        return err->code;
    }
    tt_flutter_result *r = tt_flutter_result_alloc(n, ksw ? o->nksweep : o->nV);
    int rc;
    if (!r) rc = TT_ERR(err, TT_ENOMEM, "out of memory");
    else if (!(rc = tt_flutter_result_keep_vectors(r, n, err))) {
        snprintf(r->solver, sizeof r->solver, "%s", tt_flutter_solver_name(o->solver));
        r->rho = sys->rho;
        r->mach = sys->mach;
        r->bref = sys->bref;
        rc = ksw ? tt_flutter_ksweep(&w, r, err) : pknl ? tt_flutter_pknl_sweep(&w, r, err)
                                                        : tt_flutter_vsweep(&w, r, err);
        /* PKNL, like p-k, follows the aperiodic roots itself */
        if (!rc && o->solver != TT_SOLVER_PK && !pknl) rc = static_divergence(&w, r, err);
        /* beyond the table Q is extrapolated (ttail-methods(7) 6.11) */
        if (!rc) tt_flutter_result_resolve(r, r->kmesh, sys->tab ? w.kmax : INFINITY);
    }
    tt_flutter_ws_free(&w);
    if (rc) { tt_flutter_result_free(r); return rc; }
    *out = r;
    return TT_OK;
}
