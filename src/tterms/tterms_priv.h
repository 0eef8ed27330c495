/* Internals of the tterms area shared by its files: the steady horseshoe
 * field (field.c), the loaded-equilibrium basis per unit angle (basis.c),
 * the per-k coefficients of Q as a polynomial in the angles (coef.c) and
 * the cache (tterms.c). ttail-methods(7) 4.7 states the decomposition. */
#ifndef TT_TTERMS_PRIV_H
#define TT_TTERMS_PRIV_H

#include <complex.h>
#include "aero/aero.h"
#include "core/progress.h"
#include "tterms.h"

struct tt_model;

#define TT_TTERMS_CUTOFF 1e-5   /* field points this close to a vortex line get nothing from it */
#define TT_TTERMS_STAGE "T-tail terms"
#define TT_TTERMS_MAXDIR 17     /* directions of a basis: aoa and up to 16 pivoted surfaces */

/* Steady horseshoes: bound ends P1 -> P3 and legs from them along the
 * boxes' own directions; or, displaced by a mode (TL, TR not NULL), each
 * leg bound on the surface from its end to the strip's trailing edge (TL,
 * TR, moved with the surface) and trailing from there along the boxes'
 * own direction, the free stream's: the wake does not turn with the
 * surface (ttail-methods(7) 4.3). */
typedef struct tt_hs {
    const double (*P1)[3], (*P3)[3];
    const double (*TL)[3], (*TR)[3];
    /* the published model (4.8): no TL, TR; the legs from the bound ends
     * along EL, ER, turned with the surface (NULL: the boxes' own) */
    const double (*EL)[3], (*ER)[3];
} tt_hs;

/* v[a] = sum_s g0[a n + s] (velocity of unit horseshoe s of h at p), a < ng,
 * floor images reflected in z = 0 with the sides swapped. eL0, eR0 are the
 * boxes' own leg directions; when p0 is given, vortex lines of the boxes
 * through p0 are left out (a segment's own vortex, moving with it). */
void tt_tterms_hs_field(const tt_boxes *b, const double (*eL0)[3], const double (*eR0)[3],
                        const tt_hs *h, const double *g0, int ng, int floor, const double p[3],
                        const double *p0, double (*v)[3]);
/* The velocity at p of the boxes' own unit horseshoe s (images per floor). */
void tt_tterms_hs_unit(const tt_boxes *b, const double (*eL0)[3], const double (*eR0)[3], int s,
                       int floor, const double p[3], double v[3]);

/* The loaded equilibrium, linear in the angles: na directions, each an
 * angle vector (aoa, incidences by surface [deg]); every field below is
 * that direction's, per unit V and q. Arrays [a][...] are direction-major. */
typedef struct tt_basis {
    int n, nseg, nm, na, csir, floor;
    int published;              /* CSIR's published model (4.8): horseshoes turned whole, box
                                 * pressure as circulation */
    tt_boxes *boxes;            /* without incidence and aoa: every term lives here */
    tt_boxmodes *bm;
    double *block;              /* one allocation for the arrays below */
    double (*eL)[3], (*eR)[3];  /* leg directions of each box's horseshoe */
    double (*seg_l)[3], (*seg_mid)[3];      /* chordwise segments 2p, 2p+1 */
    double (*seg_u)[3], (*seg_th)[3];       /* their motion [(h nseg + g)] */
    double *g0, *seg_g0;        /* [a n + p], [a nseg + g] */
    double (*F0)[3];            /* [a n + p]: dcp0 A N */
    double (*F0inc)[3];         /* [a n + p]: the part of F0 from the incidences (AiM 4.2) */
    double (*fs)[3];            /* [a]: free stream beyond ex (aoa) */
    double (*dN)[3];            /* [a n + p]: normal change by the incidences */
    double (*v0_load)[3], (*v0_seg)[3];     /* [a n + p], [a nseg + g] */
    double *unit;               /* (3 n + 3 nseg) x n: unit horseshoe velocities at the load
                                 * then segment points, column s = source */
    /* CSIR only */
    double *dw;                 /* [a (nm n) + h n + p]: enhanced normalwash */
    double (*dv0_load)[3], (*dv0_seg)[3];   /* [a (nm n) + h n + p], [a (nm nseg) + h nseg + g] */
    /* the quadratic-mode term per direction [a nm nm + i + nm j]: F0_x psi_x, the rest */
    double *quad_x, *quad_yz;
} tt_basis;

/* The basis of the model's loaded equilibrium for the directions dirs
 * (na angle vectors of 1 + nsurf entries: aoa, then incidence by surface).
 * CSIR fields only when csir; published: those of CSIR's published model (4.8). */
int tt_tterms_basis_build(const struct tt_model *m, const struct tt_modes *md, int nm,
                          const tt_aero_opts *o, int csir, int published, const double *dirs, int na,
                          const tt_progress *pr, int *done, int total, tt_basis **out, tt_err *err);
void tt_tterms_basis_free(tt_basis *b);
/* Progress steps of a basis build. */
int tt_tterms_basis_steps(int nm, int csir);

/* Q(k) of one method at one k as a polynomial in the direction weights
 * alpha_1..na (alpha_0 = 1): dlm the DLM part, grp[g][mono(a, b)] the
 * coefficient of alpha_a alpha_b (a <= b) of term group g, nm x nm each.
 * KJ and CV: CSIR's loads, or AiM's strip-theory terms (CV the circulation
 * following the airspeed, weight cv - 1); PAPER and PAPER_CV: AiM's paper
 * variant (PAPER_CV weight cv). _X the chordwise parts. */
enum { TT_GRP_PRESS, TT_GRP_KJ_YZ, TT_GRP_KJ_X, TT_GRP_CV_YZ, TT_GRP_CV_X, TT_GRP_PAPER_YZ, TT_GRP_PAPER_X,
       TT_GRP_PAPER_CV_YZ, TT_GRP_PAPER_CV_X, TT_NGRP };
typedef struct tt_coef {
    int nm, na;
    double complex *dlm;        /* nm x nm */
    double complex *grp;        /* [((g (na+1) + a) (na+1) + b) nm nm] */
} tt_coef;

/* lu: the factors of the DLM's A(kd) on the basis's boxes (tt_model_lu_kept),
 * or NULL to assemble and factor A here. */
int tt_tterms_coef(const tt_basis *b, double kd, const tt_aero_opts *o, int method, const tt_clu *lu,
                   tt_coef **out, tt_err *err);
void tt_tterms_coef_free(tt_coef *c);
/* Q = the polynomial at alpha (na weights) with the toggles of t, nm x nm. */
void tt_tterms_combine(const tt_basis *b, const tt_coef *c, const double *alpha,
                       const tt_tterms_opts *t, tt_cmat *Q);

#endif
