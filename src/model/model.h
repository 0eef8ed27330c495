/* A ttail model: a structure (beams, masses, clamps), lifting surfaces
 * splined to it, and the caches derived from them. Each part is owned by
 * its engine module; this struct only ties them together.
 * Owner: the model area (src/model), above structure and aero, whose
 * objects it holds, and below every area that computes on a whole model
 * (tterms, uvlm). */
#ifndef TT_MODEL_H
#define TT_MODEL_H

#include <stddef.h>
#include "core/error.h"
#include "aero/aero.h"

struct tt_model_slots;   /* the cache registry, private to model.c */

/* A cache an engine area keeps with the model: its data and the function
 * that frees it (tt_model_free calls it). The owner keys its entries by
 * the model's revision, so an edit invalidates them, or, for what depends
 * on the aerodynamic geometry alone, by aero_revision. */
typedef struct tt_model_slot {
    void *data;
    void (*free)(void *data);
} tt_model_slot;

typedef struct tt_model {
    char name[128];
    double bref;              /* reference semi-chord [m]: k = omega*bref/V */
    struct tt_struct *st;
    struct tt_aero *aero;
    unsigned long revision;   /* bumped on every edit; caches compare it */
    unsigned long aero_revision; /* bumped by edits that can change the aerodynamic
                                    geometry; the caches of geometry alone (AICs,
                                    their factors) compare it instead */
    /* The caches of the areas above, one slot per key (tt_model_slot_of),
     * in a table allocated with the model so that an area can fill its
     * slot through a const model. */
    struct tt_model_slots *slots;
    /* A repanelled copy (tt_model_repanel) shares its original's structure:
     * st_owner is the original, which lists its copies (copies, linked by
     * next_copy) and lives on, released, until the last of them is freed;
     * an edit of any of them touches them all. */
    struct tt_model *st_owner, *copies, *next_copy;
    int released;
} tt_model;

tt_model *tt_model_alloc(const char *name, double bref);
void tt_model_free(tt_model *m);
/* Any edit: bumps aero_revision of m and the revision of m and of every
 * model sharing its structure. */
void tt_model_touch(tt_model *m);
/* An edit of structural properties alone: the revisions of every model
 * sharing the structure, not aero_revision (the caches of the aerodynamic
 * geometry are kept). */
void tt_model_touch_structure(tt_model *m);
/* A new model named as m, with m's bref, m's structure shared (not copied:
 * an edit of it is an edit of both) and a copy of m's lifting surfaces with
 * their box counts scaled by fchord and fspan (tt_aero_repanel,
 * ttail-methods(7) 6.12). Freed with tt_model_free, in any order with m;
 * an edit of either (tt_model_touch) drops the caches of both. */
int tt_model_repanel(tt_model *m, double fchord, double fspan, tt_model **out, tt_err *err);

/* The cache slot of m named key (a string that outlives m, a literal: an
 * area names its own, "tterms", "uvlm"), empty ({NULL, NULL}) until its
 * owner fills it; NULL when the table is full (TT_MODEL_SLOTS keys), which
 * the owner treats as having no cache. A repanelled copy has slots of its
 * own. (The table's size: twice the areas that keep a cache today.) */
#define TT_MODEL_SLOTS 8
tt_model_slot *tt_model_slot_of(const tt_model *m, const char *key);

/* The parts of m the GAFs of the DLM read (aero.h): its surfaces, which
 * keep the GAF and A(k) caches, its structure, bref and revisions. */
tt_aero_src tt_model_aero_src(const tt_model *m);
/* tt_aero_gaf and tt_aero_lu_kept (aero.h) on the parts of m. */
int tt_model_gaf(const tt_model *m, const struct tt_modes *md, int nmodes,
                 const double *k, int nk, const tt_aero_opts *opts, tt_cmat **Q, tt_err *err);
int tt_model_lu_kept(const tt_model *m, const tt_boxes *b, double kdim, const tt_aero_opts *o,
                     const tt_clu **lu, tt_clu **own, tt_err *err);

#endif
