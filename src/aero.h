/* Lifting surfaces, box geometry, steady VLM, DLM AICs, splines to the
 * structure and generalised aerodynamic forces.
 * Owner: the aero area (surface.c, vlm.c, dlm.c, spline.c, gaf.c, l_aero.c). */
#ifndef TT_AERO_H
#define TT_AERO_H

#include <stddef.h>
#include "error.h"
#include "linalg.h"

#include "structure.h"

struct tt_model;

typedef struct tt_aero tt_aero;

/* A trapezoidal lifting surface as the user defined it (CAERO1-like). Strips
 * run from le[0] to le[1]; the normal is x cross (le[1]-le[0]). Other
 * methods (UVLM) build their own lattices from this description. */
typedef struct tt_surface {
    char name[64];
    double le[2][3];        /* leading-edge points of the two side edges */
    double chord[2];        /* chords along +x at le[0] and le[1] */
    int nspan, nchord;
    double *span_frac;      /* nspan+1 strip edges in [0,1] */
    double *chord_frac;     /* nchord+1 box edges in [0,1] */
    tt_attach attach;       /* structure the surface follows */
    int has_pivot;
    double pivot[3];        /* incidence rotates about the spanwise axis through pivot */
} tt_surface;

int tt_aero_nsurfaces(const tt_aero *a);
const tt_surface *tt_aero_surface(const tt_aero *a, int i);

tt_aero *tt_aero_alloc(void);
void tt_aero_free(tt_aero *a);
/* One line for print(model): "2 surfaces, 48 boxes". */
void tt_aero_describe(const tt_aero *a, char *buf, size_t n);

/* Options of an aerodynamic evaluation. */
typedef struct tt_aero_opts {
    double mach;
    int floor;              /* image system in z = 0 */
    int quartic;            /* quartic spanwise scheme (Desmarais) instead of parabolic */
    double aoa;             /* whole-model angle of attack [deg] */
    int nincidence;         /* incidences per surface [deg], by surface index */
    const double *incidence;
} tt_aero_opts;

/* Generalised aerodynamic forces per unit dynamic pressure,
 * force = q Q(k) xi, for the first nmodes modes at each reduced frequency
 * k[i] = omega bref / V (Q[i] is nmodes x nmodes, allocated by the callee). */
int tt_aero_gaf(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                const double *k, int nk, const tt_aero_opts *opts, tt_cmat **Q, tt_err *err);

#endif
