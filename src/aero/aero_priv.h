/* Private parts of the aero area shared by its C files. */
#ifndef TT_AERO_PRIV_H
#define TT_AERO_PRIV_H

#include "aero.h"
#include "core/vec3.h"

struct tt_gaf_cache;

struct tt_aero {
    int n, cap;
    tt_surface *s;
    struct tt_gaf_cache *cache;   /* GAFs already computed (gaf.c) */
};

void tt_gaf_cache_free(struct tt_gaf_cache *c);

/* Rows rows[0..nr-1] of the AICs A(kdim[i]) (dlm.c), R[i] nr x n
 * row-major: R[i][r * n + j] = A(rows[r], j); rows = NULL: all n rows,
 * i.e. A^T in column-major order. */
int tt_dlm_rows_list(const tt_boxes *b, const int *rows, int nr, const double *kdim, int nk,
                     const tt_aero_opts *o, double complex *const *R, tt_err *err);

#endif
