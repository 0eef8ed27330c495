/* T-tail aerodynamic terms of a loaded equilibrium added to the standard
 * DLM: the "AiM" supplementary terms (ttail-methods(7) 4.2) and the CSIR
 * enhanced DLM (ttail-methods(7) 4.3, 4.4). Both are reconstructions (the original
 * papers were not available); tterms.c lists which terms each includes.
 * Both reduce exactly to the DLM (tt_model_gaf) when the steady load is
 * zero. Owner: the tterms area (tterms.c, field.c, basis.c, coef.c). */
#ifndef TT_TTERMS_H
#define TT_TTERMS_H

#include "aero/aero.h"
#include "core/progress.h"

struct tt_model;
struct tt_modes;

enum { TT_TTERMS_AIM = 1, TT_TTERMS_CSIR = 2 };

typedef struct tt_tterms_opts {
    int method;             /* TT_TTERMS_AIM or TT_TTERMS_CSIR */
    int quadratic;          /* add sum_p F0_p . psi_ij(p) (quadratic mode components) */
    int chordwise;          /* 0: drop the x (chordwise) components of the added forces */
    double cv;              /* AiM: total quasi-steady factor of the load change with
                             * fore-aft velocity at incidence, dL = L0 cv (-u_x')/U (default 2:
                             * 1 from Kutta-Joukowski, 1 from the circulation following the
                             * airspeed; the load of aoa gets the first only, ttail-methods(7) 4.2) */
    int paper;              /* AiM: the paper's terms (tilting of F0, cv on every load, the
                             * sideslip's normal force only) instead of the strip-theory set */
    int cache;              /* 0: compute at the angles directly, bypassing the model's cache */
    int published;          /* CSIR: the paper's model as ttail had it before (ttail-methods(7)
                             * 4.8): steady horseshoes turned whole with the surface, the DLM's
                             * box pressure taken as circulation */
    tt_progress progress;   /* stage "T-tail terms": basis fields, then one step per new k */
} tt_tterms_opts;

/* Defaults: CSIR, quadratic and chordwise on, cv = 2, AiM's strip-theory terms, cached,
 * no progress. */
void tt_tterms_opts_init(tt_tterms_opts *o);

/* Q(k) = Q_DLM(k) + T-tail terms, per unit dynamic pressure, for the first
 * nmodes modes at k[i] = omega bref / V (Q[i] nmodes x nmodes, allocated
 * here): tt_model_gaf's signature plus the method and toggles in t. The
 * steady load is the linearised VLM at o's incidences and aoa; Q_DLM and
 * the terms use the boxes without incidence and aoa (small-angle frame), so
 * Q_DLM is tt_model_gaf at zero incidence. o->ysym (half models) is refused.
 * Q is a polynomial of degree 2 in the angles (ttail-methods(7) 4.7): the
 * model keeps its coefficients per modes, Mach, floor, scheme, method and
 * k until the next edit, so a new incidence, aoa or toggle is a sum of
 * cached matrices (t->cache = 0 computes at the angles directly). */
int tt_tterms_gaf(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                  const double *k, int nk, const tt_aero_opts *o, const tt_tterms_opts *t,
                  tt_cmat **Q, tt_err *err);

/* What the model's T-tail cache holds now (entries of its revision) and has
 * done since the model was made: k values answered from it and computed. */
typedef struct tt_tterms_stats {
    int bases, coefs;
    unsigned long hits, misses, basis_builds;
} tt_tterms_stats;
void tt_tterms_cache_stats(const struct tt_model *m, tt_tterms_stats *s);

/* Consistency check: generalised steady forces per unit dynamic pressure,
 * G[j] = sum_p phi_j(l_p) . dcp_p A_p N_p (j < nmodes), of the steady VLM
 * solved on the boxes with every corner displaced by eps * phi_mode
 * (linear kinematics, loads along the displaced normals). Central
 * differences in eps give the k -> 0 GAF of a fully linearised steady VLM. */
int tt_tterms_steady_gforce(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                            const tt_aero_opts *o, int mode, double eps, double *G, tt_err *err);

#endif
