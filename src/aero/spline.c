/* Splines from the structure to the boxes (physics.md §1.9): every box
 * point follows tt_modes_point (rigid arm to the beam's elastic axis, or
 * rigid motion with a node); normalwash from the rotations (slope) and the
 * translations (velocity). */
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"

void tt_boxmodes_free(tt_boxmodes *bm)
{
    if (!bm) return;
    free(bm->uj); free(bm->tj); free(bm->ul); free(bm->tl); free(bm->uk); free(bm->tk);
    free(bm);
}

tt_boxmodes *tt_boxmodes_alloc(int n, int nmodes)
{
    tt_boxmodes *bm = calloc(1, sizeof *bm);
    if (!bm) return NULL;
    bm->n = n;
    bm->nmodes = nmodes;
    size_t m = (size_t)n * (size_t)(nmodes > 0 ? nmodes : 1);
    double (**f[])[3] = { &bm->uj, &bm->tj, &bm->ul, &bm->tl, &bm->uk, &bm->tk };
    for (int i = 0; i < 6; i++) {
        *f[i] = calloc(m, sizeof(double[3]));
        if (!*f[i]) { tt_boxmodes_free(bm); return NULL; }
    }
    return bm;
}

int tt_aero_spline(const tt_aero *a, const struct tt_struct *st, const tt_boxes *b,
                   const struct tt_modes *md, int nmodes, tt_boxmodes **out, tt_err *err)
{
    *out = NULL;
    if (nmodes < 1 || nmodes > md->n)
        return TT_ERR(err, TT_EINVAL, "nmodes must be in 1..%d (got %d)", md->n, nmodes);
    if (b->nsurf != a->n) return TT_ERR(err, TT_EINVAL, "boxes do not belong to this model");
    tt_boxmodes *bm = tt_boxmodes_alloc(b->n, nmodes);
    if (!bm) return TT_ERR(err, TT_ENOMEM, "out of memory");
    for (int h = 0; h < nmodes; h++)
        for (int j = 0; j < b->n; j++) {
            tt_attach at = a->s[b->surf[j]].attach;
            if (at.kind == TT_ATTACH_NONE) continue;
            size_t i = (size_t)h * b->n + j;
            if (tt_modes_point(st, md, h, at, b->ctrl[j], bm->uj[i], bm->tj[i], err) ||
                tt_modes_point(st, md, h, at, b->load[j], bm->ul[i], bm->tl[i], err) ||
                tt_modes_point(st, md, h, at, b->mid[j], bm->uk[i], bm->tk[i], err)) {
                tt_boxmodes_free(bm);
                return err->code;
            }
        }
    *out = bm;
    return TT_OK;
}

int tt_aero_normalwash(const tt_boxes *b, const tt_boxmodes *bm, tt_mat *W1, tt_mat *W2)
{
    if (W1->rows != b->n || W1->cols != bm->nmodes || W2->rows != b->n || W2->cols != bm->nmodes)
        return TT_EINVAL;
    for (int h = 0; h < bm->nmodes; h++)
        for (int j = 0; j < b->n; j++) {
            size_t i = (size_t)h * b->n + j;
            const double *N = b->normal[j], *t = bm->tj[i], *u = bm->uj[i];
            /* N . (e_x x theta) = N_y (-theta_z) + N_z theta_y */
            TT_AT(W1, j, h) = -N[1] * t[2] + N[2] * t[1];
            TT_AT(W2, j, h) = -tt_v3_dot(N, u);
        }
    return TT_OK;
}

int tt_aero_gaf_from_qjj(const tt_boxes *b, const tt_boxmodes *bm, const tt_cmat *Qjj,
                         double kdim, tt_cmat **Q, tt_err *err)
{
    *Q = NULL;
    int n = b->n, nm = bm->nmodes;
    if (Qjj->rows != n || Qjj->cols != n) return TT_ERR(err, TT_EINVAL, "Qjj must be %d x %d", n, n);
    tt_mat *W1 = tt_mat_alloc(n, nm), *W2 = tt_mat_alloc(n, nm);
    tt_cmat *W = tt_cmat_alloc(n, nm), *T = tt_cmat_alloc(n, nm), *L = tt_cmat_alloc(n, nm);
    tt_cmat *R = tt_cmat_alloc(nm, nm);
    if (!W1 || !W2 || !W || !T || !L || !R) {
        tt_mat_free(W1); tt_mat_free(W2); tt_cmat_free(W); tt_cmat_free(T); tt_cmat_free(L);
        tt_cmat_free(R);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    tt_aero_normalwash(b, bm, W1, W2);
    for (int h = 0; h < nm; h++)
        for (int j = 0; j < n; j++) {
            TT_AT(W, j, h) = TT_AT(W1, j, h) + I * kdim * TT_AT(W2, j, h);
            /* generalised force weights: area times the load point's motion along N */
            TT_AT(L, j, h) = b->area[j] * tt_v3_dot(b->normal[j], bm->ul[(size_t)h * n + j]);
        }
    tt_linalg_zgemm('N', 'N', 1, Qjj, W, 0, T);
    tt_linalg_zgemm('T', 'N', 1, L, T, 0, R);
    tt_mat_free(W1); tt_mat_free(W2); tt_cmat_free(W); tt_cmat_free(T); tt_cmat_free(L);
    *Q = R;
    return TT_OK;
}
