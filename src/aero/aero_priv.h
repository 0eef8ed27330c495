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

#endif
