/* A table of n x n complex matrices Q(k) at a few reduced frequencies,
 * interpolated entry by entry: the one Q(k) table of m:gaf's gaftable and
 * of the flutter solvers.
 *
 * The k list may come in any order: it is sorted here (a repeated k is an
 * error), and lookups bisect. Piecewise linear or natural cubic spline;
 * outside the table both continue along the tangent of the end piece: for
 * the spline that is the end cubic's tangent at the end node, so Q and
 * dQ/dk stay continuous there (the solvers' Newton and g-method steps use
 * dQ/dk) and, the natural spline having no curvature at its ends, the
 * extension is its smooth continuation. A chord through the last two nodes
 * would put a kink at the end node. */
#ifndef TT_QTAB_H
#define TT_QTAB_H

#include <complex.h>
#include "error.h"
#include "linalg.h"

typedef enum { TT_QTAB_LINEAR = 0, TT_QTAB_SPLINE } tt_qtab_interp;

typedef struct tt_qtab {
    int n, nk;
    tt_qtab_interp interp;      /* TT_QTAB_SPLINE only with 3 or more k */
    double *k;                  /* nk, ascending, distinct */
    double complex *q;          /* nk blocks of n*n, column-major */
    double complex *d2;         /* spline second derivatives (NULL when linear) */
} tt_qtab;

/* Copies k and the nk matrices Q (each n x n). */
tt_qtab *tt_qtab_alloc(int n, int nk, const double *k, tt_cmat *const *Q, tt_qtab_interp interp,
                       tt_err *err);
void tt_qtab_free(tt_qtab *t);
/* Q(k) into Q (n x n) and, when dQ is not NULL, dQ/dk. */
void tt_qtab_eval(const tt_qtab *t, double k, tt_cmat *Q, tt_cmat *dQ);

#endif
