/* Interpolation constraints (Nastran's RBE3, ttail-methods(7) 2.7): the
 * reference node follows the weighted least-squares rigid fit of the
 * translations of other nodes. reduce.c eliminates the rows built here. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "structure_priv.h"

void tt_rbe3_free_all(tt_struct *st)
{
    for (int i = 0; i < st->nrbe3s; i++) {
        free(st->rbe3s[i].node);
        free(st->rbe3s[i].comp);
        free(st->rbe3s[i].w);
    }
    free(st->rbe3s);
    st->rbe3s = NULL;
    st->nrbe3s = st->caprbe3s = 0;
}

int tt_struct_add_rbe3(tt_struct *st, int ref, int refc, int n, const int *node, const int *comp,
                       const double *w, tt_err *err)
{
    if (ref < 0 || ref >= st->nnodes) return TT_ERR(err, TT_EINVAL, "unknown node %d", ref);
    if (refc < 1 || refc > 63) return TT_ERR(err, TT_EINVAL, "no components of the reference node");
    if (n < 1) return TT_ERR(err, TT_EINVAL, "no independent nodes");
    for (int i = 0; i < n; i++) {
        if (node[i] < 0 || node[i] >= st->nnodes) return TT_ERR(err, TT_EINVAL, "unknown node %d", node[i]);
        if (node[i] == ref) return TT_ERR(err, TT_EINVAL, "the reference node is also an independent one");
        if (comp[i] < 1 || comp[i] > 7)
            return TT_ERR(err, TT_EINVAL, "independent node %d: only translations (components 1 to 3) are supported", i + 1);
        if (!(w[i] > 0) || isinf(w[i]))
            return TT_ERR(err, TT_EINVAL, "independent node %d: the weight must be positive and finite (got %g)", i + 1, w[i]);
    }
    if (st->nrbe3s == st->caprbe3s) {
        int nc = st->caprbe3s ? 2 * st->caprbe3s : 4;
        tt_rbe3 *p = realloc(st->rbe3s, (size_t)nc * sizeof *p);
        if (!p) return TT_ERR(err, TT_ENOMEM, "out of memory");
        st->rbe3s = p;
        st->caprbe3s = nc;
    }
    tt_rbe3 r = { ref, refc, n, malloc((size_t)n * sizeof(int)), malloc((size_t)n * sizeof(int)),
                  malloc((size_t)n * sizeof(double)) };
    if (!r.node || !r.comp || !r.w) {
        free(r.node); free(r.comp); free(r.w);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    memcpy(r.node, node, (size_t)n * sizeof(int));
    memcpy(r.comp, comp, (size_t)n * sizeof(int));
    memcpy(r.w, w, (size_t)n * sizeof(double));
    double *C = malloc((size_t)18 * n * sizeof *C);
    int rc = C ? TT_OK : TT_ERR(err, TT_ENOMEM, "out of memory");
    /* the fit must exist now, not at the first modal analysis */
    if (rc == TT_OK) rc = tt_rbe3_rows(st, &r, C, err);
    free(C);
    if (rc) { free(r.node); free(r.comp); free(r.w); return rc; }
    st->rbe3s[st->nrbe3s++] = r;
    st->rev++;
    return TT_OK;
}

/* Row g of component k of a rigid motion (u0, theta) at the reference,
 * seen at offset d: u0_k + (theta x d)_k. */
static void fit_row(int k, const double d[3], double g[6])
{
    int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    memset(g, 0, 6 * sizeof *g);
    g[k] = 1;
    g[3 + k1] = d[k2];
    g[3 + k2] = -d[k1];
}

/* The normal equations A a = sum w g u of the fit, A inverted by
 * Gauss-Jordan with partial pivoting (6 by 6). */
int tt_rbe3_rows(const tt_struct *st, const tt_rbe3 *r, double *C, tt_err *err)
{
    double A[6][12] = { { 0 } }, g[6], d[3], scale = 0;
    const double *x0 = st->nodes[r->ref].x;
    for (int i = 0; i < r->n; i++)
        for (int k = 0; k < 3; k++) d[k] = st->nodes[r->node[i]].x[k] - x0[k], scale = fmax(scale, fabs(d[k]));
    if (scale == 0) scale = 1;
    /* the rotations scaled by the size of the group, so the pivots compare */
    for (int i = 0; i < r->n; i++) {
        for (int k = 0; k < 3; k++) d[k] = (st->nodes[r->node[i]].x[k] - x0[k]) / scale;
        for (int k = 0; k < 3; k++) {
            if (!(r->comp[i] & (1 << k))) continue;
            fit_row(k, d, g);
            for (int a = 0; a < 6; a++)
                for (int b = 0; b < 6; b++) A[a][b] += r->w[i] * g[a] * g[b];
        }
    }
    double wmax = 0;
    for (int a = 0; a < 6; a++) { A[a][6 + a] = 1; wmax = fmax(wmax, A[a][a]); }
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int a = c + 1; a < 6; a++)
            if (fabs(A[a][c]) > fabs(A[p][c])) p = a;
        if (!(fabs(A[p][c]) > 1e-10 * wmax))
            return TT_ERR(err, TT_EINVAL, "the independent nodes do not determine a rigid motion of the "
                          "reference node (too few, or all on one line)");
        if (p != c)
            for (int b = 0; b < 12; b++) { double t = A[c][b]; A[c][b] = A[p][b]; A[p][b] = t; }
        double piv = A[c][c];
        for (int b = 0; b < 12; b++) A[c][b] /= piv;
        for (int a = 0; a < 6; a++) {
            if (a == c || A[a][c] == 0) continue;
            double f = A[a][c];
            for (int b = 0; b < 12; b++) A[a][b] -= f * A[c][b];
        }
    }
    for (int i = 0; i < r->n; i++) {
        for (int k = 0; k < 3; k++) d[k] = (st->nodes[r->node[i]].x[k] - x0[k]) / scale;
        for (int k = 0; k < 3; k++) {
            int col = 3 * i + k;
            fit_row(k, d, g);
            for (int j = 0; j < 6; j++) {
                double s = 0;
                if (r->comp[i] & (1 << k))
                    for (int b = 0; b < 6; b++) s += A[j][6 + b] * g[b];
                /* rotations back from the scaled offsets */
                C[(size_t)j * 3 * r->n + col] = r->w[i] * s / (j < 3 ? 1 : scale);
            }
        }
    }
    return TT_OK;
}
