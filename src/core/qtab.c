/* Tables of Q(k): the solvers ask for Q at many reduced frequencies, the
 * aerodynamics is computed at a few (the behaviour is in qtab.h). */
#include <stdlib.h>
#include <string.h>
#include "qtab.h"

void tt_qtab_free(tt_qtab *t)
{
    if (!t) return;
    free(t->k);
    free(t->q);
    free(t->d2);
    free(t);
}

/* Natural-spline second derivatives of every entry: one tridiagonal system
 * in k, many right-hand sides. */
static int spline_init(tt_qtab *t, tt_err *err)
{
    int nk = t->nk, nn = t->n * t->n;
    t->d2 = calloc((size_t)nk * nn, sizeof *t->d2);
    double *c = calloc((size_t)nk, sizeof *c);
    if (!t->d2 || !c) {
        free(c);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    if (nk >= 3) {
        /* Thomas algorithm; diag 2(h0+h1), off-diagonals h */
        double complex *d = t->d2;
        for (int i = 1; i < nk - 1; i++) {
            double h0 = t->k[i] - t->k[i - 1], h1 = t->k[i + 1] - t->k[i];
            double diag = 2 * (h0 + h1) - (i > 1 ? h0 * c[i - 1] : 0);
            c[i] = h1 / diag;
            for (int e = 0; e < nn; e++) {
                double complex r = 6 * ((t->q[(size_t)(i + 1) * nn + e] - t->q[(size_t)i * nn + e]) / h1
                                        - (t->q[(size_t)i * nn + e] - t->q[(size_t)(i - 1) * nn + e]) / h0);
                if (i > 1) r -= h0 * d[(size_t)(i - 1) * nn + e];
                d[(size_t)i * nn + e] = r / diag;
            }
        }
        for (int i = nk - 3; i >= 1; i--)
            for (int e = 0; e < nn; e++)
                d[(size_t)i * nn + e] -= c[i] * d[(size_t)(i + 1) * nn + e];
    }
    free(c);
    return TT_OK;
}

tt_qtab *tt_qtab_alloc(int n, int nk, const double *k, tt_cmat *const *Q, tt_qtab_interp interp,
                       tt_err *err)
{
    if (nk < 1) {
        TT_ERR(err, TT_EINVAL, "no reduced frequencies to tabulate");
        return NULL;
    }
    int nn = n * n;
    tt_qtab *t = calloc(1, sizeof *t);
    int *ord = malloc((size_t)nk * sizeof *ord);
    if (t) {
        t->k = malloc((size_t)nk * sizeof *t->k);
        t->q = malloc((size_t)nk * nn * sizeof *t->q);
    }
    if (!t || !ord || !t->k || !t->q) {
        free(ord);
        tt_qtab_free(t);
        TT_ERR(err, TT_ENOMEM, "out of memory");
        return NULL;
    }
    t->n = n;
    t->nk = nk;
    t->interp = interp == TT_QTAB_SPLINE && nk >= 3 ? TT_QTAB_SPLINE : TT_QTAB_LINEAR;
    /* insertion sort of the indices by k (lists are short) */
    for (int i = 0; i < nk; i++) {
        int j = i;
        while (j > 0 && k[ord[j - 1]] > k[i]) { ord[j] = ord[j - 1]; j--; }
        ord[j] = i;
    }
    for (int i = 0; i < nk; i++) {
        const tt_cmat *A = Q[ord[i]];
        if (A->rows != n || A->cols != n) {
            TT_ERR(err, TT_EINVAL, "Q at k = %g is %dx%d, expected %dx%d",
                   k[ord[i]], A->rows, A->cols, n, n);
            free(ord);
            tt_qtab_free(t);
            return NULL;
        }
        if (i > 0 && !(k[ord[i]] > t->k[i - 1])) {
            TT_ERR(err, TT_EINVAL, "reduced frequency %g appears twice in the table", k[ord[i]]);
            free(ord);
            tt_qtab_free(t);
            return NULL;
        }
        t->k[i] = k[ord[i]];
        memcpy(t->q + (size_t)i * nn, A->a, (size_t)nn * sizeof *t->q);
    }
    free(ord);
    if (t->interp == TT_QTAB_SPLINE && spline_init(t, err)) {
        tt_qtab_free(t);
        return NULL;
    }
    return t;
}

void tt_qtab_eval(const tt_qtab *t, double k, tt_cmat *Q, tt_cmat *dQ)
{
    int nn = t->n * t->n, nk = t->nk;
    if (nk == 1) {
        memcpy(Q->a, t->q, (size_t)nn * sizeof *Q->a);
        if (dQ) tt_cmat_zero(dQ);
        return;
    }
    /* segment i: [k_i, k_i+1], clamped to the end segments */
    int lo = 0, hi = nk - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (t->k[mid] <= k) lo = mid; else hi = mid;
    }
    int i = lo;
    double h = t->k[i + 1] - t->k[i];
    const double complex *y0 = t->q + (size_t)i * nn, *y1 = y0 + nn;
    if (t->interp == TT_QTAB_LINEAR) {
        double b = (k - t->k[i]) / h;
        for (int e = 0; e < nn; e++) {
            Q->a[e] = y0[e] + b * (y1[e] - y0[e]);
            if (dQ) dQ->a[e] = (y1[e] - y0[e]) / h;
        }
        return;
    }
    const double complex *m0 = t->d2 + (size_t)i * nn, *m1 = m0 + nn;
    double kk = k, ext = 0;
    /* beyond the ends: the end value plus the end tangent */
    if (k < t->k[0]) { kk = t->k[0]; ext = k - t->k[0]; }
    else if (k > t->k[nk - 1]) { kk = t->k[nk - 1]; ext = k - t->k[nk - 1]; }
    double A = (t->k[i + 1] - kk) / h, B = 1 - A;
    for (int e = 0; e < nn; e++) {
        double complex y = A * y0[e] + B * y1[e] + ((A * A * A - A) * m0[e] + (B * B * B - B) * m1[e]) * h * h / 6;
        double complex d = (y1[e] - y0[e]) / h - (3 * A * A - 1) / 6 * h * m0[e] + (3 * B * B - 1) / 6 * h * m1[e];
        Q->a[e] = y + ext * d;
        if (dQ) dQ->a[e] = d;
    }
}
