/* 3-vectors as double[3]: the few operations every geometric area needs.
 * cross tolerates r aliasing a or b. */
#ifndef TT_VEC3_H
#define TT_VEC3_H

#include <math.h>

static inline void tt_v3_sub(const double a[3], const double b[3], double r[3])
{ r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2]; }
static inline double tt_v3_dot(const double a[3], const double b[3])
{ return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void tt_v3_cross(const double a[3], const double b[3], double r[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    r[0] = x; r[1] = y; r[2] = z;
}
static inline double tt_v3_norm(const double a[3]) { return sqrt(tt_v3_dot(a, a)); }

#endif
