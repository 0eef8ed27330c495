/* Internals shared by the flutter solver files (not a contract). */
#ifndef TT_FLUTTER_PRIV_H
#define TT_FLUTTER_PRIV_H

#include "flutter.h"

/* Relative slack of a speed or a reduced frequency compared with the end
 * of its range: a value refined onto the end itself is inside, whatever
 * the rounding of the refinement (1e-16) or of the user's list. */
#define TT_FLUTTER_SLACK 1e-9

/* Workspace of one flutter solution (DLM-type solvers): aerodynamic
 * scratch, eigen scratch and the in-vacuo reference modes. */
typedef struct tt_flutter_ws {
    const tt_flutter_sys *sys;
    const tt_flutter_opts *o;
    int n;
    tt_cmat *Q, *dQ, *Qh;       /* Q(k), dQ/dk, scratch for differences */
    tt_mat *Minv;
    tt_mat *Ceq;                /* K, KE: structural equivalent of the viscous damping */
    tt_mat *A;                  /* 2n x 2n real (p-k) */
    tt_cmat *Ac, *Bc;           /* 2n x 2n or n x n complex */
    tt_cmat *X;                 /* eigenvectors */
    double complex *w, *wb;
    double *omega0;             /* in-vacuo circular frequencies, ascending */
    int nrigid;                 /* leading zero ones (rigid-body modes) */
    double complex *phi0;       /* in-vacuo modes, n x n, unit norm */
    double kfloor;              /* smallest positive tabulated k (Q_I/k below it) */
    double kmin, kmax;          /* reduced-frequency range of the aerodynamics */
    /* candidate roots of the last solve */
    int ncand;
    double complex *cand;       /* roots p [rad/s] */
    double complex *cvec;       /* n x ncand displacement parts, unit norm */
    double *cspeed;             /* per candidate: its speed, which the k methods find from k */
    double *cg;                 /* per candidate damping g (k-methods) */
} tt_flutter_ws;

int tt_flutter_ws_init(tt_flutter_ws *w, const tt_flutter_sys *sys, const tt_flutter_opts *o, tt_err *err);
void tt_flutter_ws_free(tt_flutter_ws *w);
/* Q at k into w->Q (and dQ/dk into w->dQ when deriv). */
int tt_flutter_ws_gaf(tt_flutter_ws *w, double k, int deriv, tt_err *err);

/* Tracking: modal assurance criterion and the combined score of a candidate
 * against a reference vector and a predicted root. */
double tt_track_mac(const double complex *a, const double complex *b, int n);
double tt_track_score(const double complex *vref, const double complex *v, int n,
                      double complex ppred, double complex p, double scale);
/* Greedy assignment of nc candidates to nm references by descending score
 * (score[i + j*nm], reference i, candidate j); assign[i] = candidate. */
void tt_track_assign(const double *score, int nm, int nc, int *assign, int *used);

/* One root of the p-k iteration at a speed (pk.c). */
typedef struct tt_flutter_root {
    double V, k, g;
    double complex p;
    double complex *vec;        /* n, owned by the caller */
    int converged;
} tt_flutter_root;
/* Iterate one tracked p-k root at speed V (density w->sys->rho) from a
 * predicted root and shape; candidates equal to the nclaimed roots already
 * claimed are penalised. */
int tt_flutter_pk_iterate(tt_flutter_ws *w, double V, double complex ppred, const double complex *vref,
                          const double complex *claimed, int nclaimed, tt_flutter_root *out, tt_err *err);

/* Sweeps (pk.c, kmethod.c, pknl.c). */
int tt_flutter_vsweep(tt_flutter_ws *w, tt_flutter_result *r, tt_err *err);
int tt_flutter_ksweep(tt_flutter_ws *w, tt_flutter_result *r, tt_err *err);
int tt_flutter_pknl_sweep(tt_flutter_ws *w, tt_flutter_result *r, tt_err *err);

#endif
