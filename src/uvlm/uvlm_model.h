/* The UVLM of a whole ttail model (uvlm_couple.c): lattice, modes at the
 * lattice vertices and the linear model, built together and kept in the
 * model's cache slot "uvlm". A second public header because it is the
 * only part of the UVLM that needs a tt_model (model/model.h): uvlm.h works
 * on a lattice alone, as the time march (uvlm_sim.h) and the C tests use
 * it, and does not pull in the model. */
#ifndef TT_UVLM_MODEL_H
#define TT_UVLM_MODEL_H

#include "structure/structure.h"
#include "uvlm.h"

struct tt_model;

typedef struct tt_uvlm_model {
    tt_uvlm_lattice *lat;
    tt_modes *modes;        /* modes, md and geo belong to the model's cache when cached */
    tt_uvlm_modal *md;
    tt_uvlm_geo *geo;
    int cached;             /* 1: reused from the cache or kept in it */
    tt_uvlm_sys *sys;
} tt_uvlm_model;

/* Estimated bytes of the dense matrices tt_uvlm_model_build allocates
 * (the lattice's AICs, the wake elimination) and, with statespace, those of
 * tt_uvlm_statespace (E and A); 0 for a model without surfaces. */
double tt_uvlm_model_bytes(const struct tt_model *m, int nmodes, const tt_uvlm_opts *o, int statespace);

/* incidence: per surface [deg] or NULL; damp: viscous damping ratio per
 * mode (nmodes values) or NULL. With o->cache, the modes, their values at
 * the lattice and the geometric part of the linear model (tt_uvlm_geo)
 * are kept with the model, keyed on everything they depend on: the model
 * revision (any edit drops them), nmodes, floor, wake, core, junction,
 * junction_core, chordwise, te_share, whether quadratic components are needed, and,
 * except with the flat junction whose lattice never moves, the incidences
 * and aoa. At most 4 entries and o->cache_bytes bytes, oldest dropped.
 * With the flat junction a new incidence copies the matrices of the
 * lattice's geometry (A0, A0w, A0^-1, the steady inverse, A0^-1 A0w) from
 * an entry of another incidence, which stays. */
int tt_uvlm_model_build(struct tt_model *m, int nmodes, const double *incidence, const double *damp,
                        const tt_uvlm_opts *o, tt_uvlm_model **out, tt_err *err);
void tt_uvlm_model_free(tt_uvlm_model *um);
/* The entries the model's cache holds, and the geometric parts (A0, A0w,
 * A0^-1, the steady inverse, A0^-1 A0w) that a new structure of the same
 * geometry (aero_revision) took over from an older one since the model
 * was made. */
void tt_uvlm_cache_stats(const struct tt_model *m, int *entries, unsigned long *geo_reused);

#endif
