/* Private parts of the aero area shared by its C files. */
#ifndef TT_AERO_PRIV_H
#define TT_AERO_PRIV_H

#include "aero.h"

struct tt_gaf_cache;

struct tt_aero {
    int n, cap;
    tt_surface *s;
    struct tt_gaf_cache *cache;   /* GAFs already computed (gaf.c) */
};

void tt_gaf_cache_free(struct tt_gaf_cache *c);

static inline void tt_v3_sub(const double a[3], const double b[3], double r[3])
{ r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2]; }
static inline double tt_v3_dot(const double a[3], const double b[3])
{ return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void tt_v3_cross(const double a[3], const double b[3], double r[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    r[0] = x; r[1] = y; r[2] = z;
}

#endif
