#include <math.h>
#include "biot.h"
#include "vec3.h"

void tt_biot_segment(const double a[3], const double b[3], const double p[3], double core,
                     double u[3])
{
    double r0[3], r1[3], r2[3], c[3];
    tt_v3_sub(b, a, r0);
    tt_v3_sub(p, a, r1);
    tt_v3_sub(p, b, r2);
    tt_v3_cross(r1, r2, c);
    double c2 = tt_v3_dot(c, c), n1 = tt_v3_norm(r1), n2 = tt_v3_norm(r2);
    /* "<=": with core = 0 a point on the line (c2 = 0) still gets nothing */
    if (c2 <= core * core * tt_v3_dot(r0, r0) || n1 < core || n2 < core) return;
    double f = (tt_v3_dot(r0, r1) / n1 - tt_v3_dot(r0, r2) / n2) / (4 * M_PI * c2);
    for (int k = 0; k < 3; k++) u[k] += f * c[k];
}

void tt_biot_segment_smooth(const double a[3], const double b[3], const double p[3], double rc,
                            double u[3])
{
    double r0[3], r1[3], r2[3], c[3];
    tt_v3_sub(b, a, r0);
    tt_v3_sub(p, a, r1);
    tt_v3_sub(p, b, r2);
    tt_v3_cross(r1, r2, c);
    double n1 = tt_v3_norm(r1), n2 = tt_v3_norm(r2);
    double d2 = tt_v3_dot(c, c) + rc * rc * tt_v3_dot(r0, r0);
    if (n1 == 0 || n2 == 0 || d2 == 0) return;
    double f = (tt_v3_dot(r0, r1) / n1 - tt_v3_dot(r0, r2) / n2) / (4 * M_PI * d2);
    for (int k = 0; k < 3; k++) u[k] += f * c[k];
}
