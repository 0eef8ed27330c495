/* A ttail model: a structure (beams, masses, clamps), lifting surfaces
 * splined to it, and the caches derived from them. Each part is owned by
 * its engine module; this struct only ties them together. */
#ifndef TT_MODEL_H
#define TT_MODEL_H

#include <stddef.h>

struct tt_struct;   /* structure.h */
struct tt_aero;     /* aero.h */

typedef struct tt_model {
    char name[128];
    double bref;              /* reference semi-chord [m]: k = omega*bref/V */
    struct tt_struct *st;
    struct tt_aero *aero;
    unsigned long revision;   /* bumped on every edit; caches compare it */
    void *uvlm_cache;         /* the UVLM's geometric parts (uvlm_couple.c), or NULL */
    void (*uvlm_cache_free)(void *cache);   /* frees uvlm_cache with the model */
} tt_model;

tt_model *tt_model_alloc(const char *name, double bref);
void tt_model_free(tt_model *m);
void tt_model_touch(tt_model *m);

#endif
