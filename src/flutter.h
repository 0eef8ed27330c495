/* Flutter solutions and their results. The result type is shared by every
 * method (DLM-based solvers here, the UVLM eigen-analysis in uvlm.c).
 * Owner: the flutter area (flutter.c, l_flutter.c, lua/ttail/flutter.lua). */
#ifndef TT_FLUTTER_H
#define TT_FLUTTER_H

#include "error.h"
#include "linalg.h"

/* One tracked mode along the speed sweep. */
typedef struct tt_flutter_curve {
    double *V, *g, *f, *k;      /* speed [m/s], damping g = 2Re(p)/Im(p), Hz, k = omega bref/V */
    double complex *p;          /* root [rad/s] */
} tt_flutter_curve;

typedef enum { TT_POINT_FLUTTER = 0, TT_POINT_DIVERGENCE } tt_point_kind;

typedef struct tt_flutter_point {
    double speed, frequency, k;
    int mode;                   /* 0-based tracked-mode index */
    tt_point_kind kind;
    int restabilising;          /* damping goes from + to - (hump mode ending) */
    int converged;              /* refinement met its tolerance */
} tt_flutter_point;

typedef struct tt_flutter_result {
    char method[16], solver[16];
    char toggles[128];          /* "floor=on quadratic=off chordwise=on" */
    char mesh[128];             /* "fin 12x8, htp 24x8; wake 10 chords" */
    double rho, mach, bref;
    int nmodes, nV;             /* curves[nmodes], each with nV entries */
    tt_flutter_curve *curves;
    int npoints;
    tt_flutter_point *points;
} tt_flutter_result;

tt_flutter_result *tt_flutter_result_alloc(int nmodes, int nV);
void tt_flutter_result_free(tt_flutter_result *r);
int tt_flutter_result_add_point(tt_flutter_result *r, const tt_flutter_point *pt, tt_err *err);

#endif
