/* Reduced-frequency sweep solvers: the K method (V-g, artificial structural
 * damping) and Nastran's KE. At each k the generalised eigenproblem gives n
 * (V, g, f) triples; modes are tracked from high k (low speed) down. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "flutter_priv.h"

/* The k sweep's lowest k without a floor from the table or the user: this
 * fraction of its highest, low enough for the slowest mode at the highest
 * speed of any practical range. */
static const double TT_KSWEEP_KLO = 1e-3;
/* The sweep covers the reduced frequencies the speed range can reach, the
 * in-vacuo frequencies widened by this factor either way: a flutter
 * frequency moves from them by far less. */
static const double TT_KSWEEP_MARGIN = 4;

/* All n roots at reduced frequency k into w->cand (pseudo-root
 * omega (g/2 + i)), w->cg (g), w->cspeed (V), w->cvec. */
static int roots_at_k(tt_flutter_ws *w, double k, tt_err *err)
{
    const tt_flutter_sys *s = w->sys;
    int n = w->n, rc;
    double b = s->bref;
    if ((rc = tt_flutter_ws_gaf(w, k, 0, err))) return rc;
    tt_cmat *A = tt_cmat_alloc(n, n), *B = tt_cmat_alloc(n, n), *X = tt_cmat_alloc(n, n);
    double complex *al = malloc((size_t)2 * n * sizeof *al), *be = al ? al + n : NULL;
    if (!A || !B || !X || !al) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto out; }
    /* the stiffness side carries the structural damping */
    tt_cmat *St = w->o->solver == TT_SOLVER_K ? B : A, *Mb = w->o->solver == TT_SOLVER_K ? A : B;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double ki = (s->KI ? TT_AT(s->KI, i, j) : 0) + (w->Ceq ? TT_AT(w->Ceq, i, j) : 0);
            TT_AT(St, i, j) = TT_AT(s->K, i, j) + I * ki;
            if (w->o->solver == TT_SOLVER_K)     /* (M + rho/2 (b/k)^2 Q) xi = (1+ig)/omega^2 K xi */
                TT_AT(Mb, i, j) = TT_AT(s->M, i, j) + 0.5 * s->rho * (b / k) * (b / k) * TT_AT(w->Q, i, j);
            else                                 /* K xi = V^2/(1+ig) ((k/b)^2 M + rho/2 Q) xi */
                TT_AT(Mb, i, j) = (k / b) * (k / b) * TT_AT(s->M, i, j) + 0.5 * s->rho * TT_AT(w->Q, i, j);
        }
    if ((rc = tt_linalg_cggev(A, B, al, be, X, err))) goto out;
    w->ncand = n;
    for (int c = 0; c < n; c++) {
        double V = NAN, g = NAN;
        if (cabs(be[c]) > 0) {
            double complex l = al[c] / be[c];
            if (creal(l) > 0) {
                if (w->o->solver == TT_SOLVER_K) {
                    g = cimag(l) / creal(l);
                    V = b / (k * sqrt(creal(l)));
                } else {
                    g = -cimag(l) / creal(l);
                    V = sqrt(creal(l * conj(l)) / creal(l));
                }
            }
        }
        double om = k * V / b;
        w->cg[c] = g;
        w->cspeed[c] = V;
        w->cand[c] = isfinite(om) ? om * (0.5 * g + I) : NAN;
        double nr = 0;
        double complex *v = w->cvec + (size_t)c * n;
        for (int i = 0; i < n; i++) { v[i] = TT_AT(X, i, c); nr += creal(v[i] * conj(v[i])); }
        nr = nr > 0 ? 1 / sqrt(nr) : 1;
        for (int i = 0; i < n; i++) v[i] *= nr;
    }
out:
    tt_cmat_free(A); tt_cmat_free(B); tt_cmat_free(X); free(al);
    return rc;
}

static double cand_score(tt_flutter_ws *w, int c, const double complex *vref, double complex ppred)
{
    int n = w->n;
    const double complex *v = w->cvec + (size_t)c * n;
    if (!isfinite(creal(w->cand[c]))) return tt_track_mac(vref, v, n) - 1;
    if (!isfinite(creal(ppred))) return tt_track_mac(vref, v, n);
    return tt_track_score(vref, v, n, ppred, w->cand[c], fmax(cabs(ppred), w->omega0[w->nrigid < n ? w->nrigid : 0]));
}

static void store(tt_flutter_ws *w, tt_flutter_result *r, int j, int i, int c, double k)
{
    tt_flutter_curve *cv = &r->curves[j];
    int n = w->n;
    cv->V[i] = w->cspeed[c];
    cv->g[i] = w->cg[c];
    cv->k[i] = k;
    cv->p[i] = w->cand[c];
    cv->f[i] = k * w->cspeed[c] / (2 * M_PI * w->sys->bref);
    memcpy(cv->vec + (size_t)i * n, w->cvec + (size_t)c * n, (size_t)n * sizeof *cv->vec);
}

/* Best candidate for a reference shape and predicted root. */
static int pick(tt_flutter_ws *w, const double complex *vref, double complex ppred)
{
    int best = 0;
    double bs = -INFINITY;
    for (int c = 0; c < w->ncand; c++) {
        double s = cand_score(w, c, vref, ppred);
        if (s > bs) { bs = s; best = c; }
    }
    return best;
}

/* The refinement of a crossing in reduced frequency: both ends' roots and
 * shapes; the trial is candidate `pick` of the last roots_at_k. */
typedef struct kbracket {
    tt_flutter_ws *w;
    double complex pa, pb, *va, *vb;
    int pick;
} kbracket;

static int kbracket_solve(void *ctx, double k, double t, double *g, double *V, tt_err *err)
{
    kbracket *br = ctx;
    TT_CHECK_INTERRUPT(err);
    int rc = roots_at_k(br->w, k, err);
    if (rc) return rc;
    br->pick = pick(br->w, t < 0.5 ? br->va : br->vb, br->pa + t * (br->pb - br->pa));
    *g = br->w->cg[br->pick];
    *V = br->w->cspeed[br->pick];
    return TT_OK;
}

static void kbracket_keep(void *ctx, int end)
{
    kbracket *br = ctx;
    tt_flutter_ws *w = br->w;
    *(end ? &br->pb : &br->pa) = w->cand[br->pick];
    memcpy(end ? br->vb : br->va, w->cvec + (size_t)br->pick * w->n, (size_t)w->n * sizeof *br->va);
}

/* g = 0 of mode j between grid entries i and i+1, refined in k; recorded
 * when its speed is in the requested range. */
static int refine(tt_flutter_ws *w, tt_flutter_result *r, int j, int i, tt_err *err)
{
    const tt_flutter_curve *cv = &r->curves[j];
    const tt_flutter_opts *o = w->o;
    int n = w->n, rc;
    double complex *va = malloc((size_t)2 * n * sizeof *va);
    if (!va) return TT_ERR(err, TT_ENOMEM, "out of memory");
    kbracket br = { .w = w, .pa = cv->p[i], .pb = cv->p[i + 1], .va = va, .vb = va + n };
    memcpy(br.va, cv->vec + (size_t)i * n, (size_t)n * sizeof *va);
    memcpy(br.vb, cv->vec + (size_t)(i + 1) * n, (size_t)n * sizeof *va);
    tt_flutter_refine rf = { kbracket_solve, kbracket_keep, &br, o->vtol };
    tt_flutter_end a = { cv->k[i], cv->g[i], cv->V[i] }, b = { cv->k[i + 1], cv->g[i + 1], cv->V[i + 1] };
    double ks;
    int conv;
    rc = tt_flutter_refine_root(&rf, a, b, &ks, &conv, err);
    double Vs = rc ? NAN : w->cspeed[br.pick];
    int in_range = o->nV == 0 || (Vs >= o->V[0] * (1 - TT_FLUTTER_SLACK)
                                  && Vs <= o->V[o->nV - 1] * (1 + TT_FLUTTER_SLACK));
    if (!rc && in_range) {
        int up = cv->V[i + 1] > cv->V[i];      /* does speed grow along the sweep here? */
        double g0 = up ? cv->g[i] : cv->g[i + 1], g1 = up ? cv->g[i + 1] : cv->g[i];
        tt_flutter_point pt = {
            .speed = Vs, .frequency = ks * Vs / (2 * M_PI * w->sys->bref), .k = ks, .mode = j,
            .kind = TT_POINT_FLUTTER, .restabilising = g0 >= 0 && g1 < 0,
            .converged = isfinite(Vs) && conv,
        };
        rc = tt_flutter_result_add_point(r, &pt, err);
    }
    free(va);
    return rc;
}

int tt_flutter_ksweep(tt_flutter_ws *w, tt_flutter_result *r, tt_err *err)
{
    const tt_flutter_opts *o = w->o;
    int n = w->n, nk = o->nksweep, rc = TT_OK;
    double b = w->sys->bref;
    double klo = o->klo > 0 ? o->klo : (w->kfloor > 0 ? w->kfloor : TT_KSWEEP_KLO * w->kmax);
    double khi = o->khi > 0 ? o->khi : w->kmax;
    if (o->nV > 0) {   /* only the reduced frequencies the speed range can reach */
        khi = fmin(khi, TT_KSWEEP_MARGIN * w->omega0[n - 1] * b / o->V[0]);
        klo = fmax(klo, (1 / TT_KSWEEP_MARGIN) * w->omega0[0] * b / o->V[o->nV - 1]);
    }
    if (!(klo > 0 && khi > klo))
        return TT_ERR(err, TT_EINVAL, "no reduced frequencies to sweep (k from %g to %g)", klo, khi);
    double *score = malloc((size_t)n * n * sizeof *score);
    int *assign = malloc((size_t)2 * n * sizeof *assign), *used = assign ? assign + n : NULL;
    if (!score || !assign) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto out; }
    for (int i = 0; i < nk; i++) {
        double k = khi * pow(klo / khi, (double)i / (nk - 1));
        if ((rc = roots_at_k(w, k, err))) goto out;
        for (int j = 0; j < n; j++) {
            const tt_flutter_curve *cv = &r->curves[j];
            const double complex *vref = i == 0 ? w->phi0 + (size_t)j * n : cv->vec + (size_t)(i - 1) * n;
            /* first k: the in-vacuo order; then the previous root, extrapolated */
            double complex pp = i == 0 ? I * w->omega0[j] : cv->p[i - 1];
            if (i >= 2) pp += cv->p[i - 1] - cv->p[i - 2];
            for (int c = 0; c < n; c++) score[j + (size_t)c * n] = cand_score(w, c, vref, pp);
        }
        tt_track_assign(score, n, n, assign, used);
        for (int j = 0; j < n; j++) store(w, r, j, i, assign[j], k);
        tt_progress_report(&o->progress, "k sweep", i + 1, nk);
        TT_CHECK_INTERRUPT(err);
    }
    for (int j = 0; j < n; j++) {
        const tt_flutter_curve *cv = &r->curves[j];
        for (int i = 0; i + 1 < nk; i++)
            if (tt_flutter_crosses(cv->g[i], cv->g[i + 1]))
                if ((rc = refine(w, r, j, i, err))) goto out;
    }
out:
    free(score);
    free(assign);
    return rc;
}
