/* Structural model: nodes, 3-D beams, lumped masses, rigid links, clamps;
 * modal analysis, mode shapes at any point and quadratic mode components.
 * Owner: the structure area (structure.c, beam.c, modes.c, l_struct.c). */
#ifndef TT_STRUCTURE_H
#define TT_STRUCTURE_H

#include <stddef.h>
#include "error.h"
#include "linalg.h"

typedef struct tt_struct tt_struct;

tt_struct *tt_struct_alloc(void);
void tt_struct_free(tt_struct *st);
/* One line for print(model): "41 nodes, 2 beams, 240 DOF". */
void tt_struct_describe(const tt_struct *st, char *buf, size_t n);

/* Modes: mass-normalised, ascending. phi holds 6 DOF per node (ux uy uz
 * rx ry rz, global axes) for every node, constrained DOF included as zero,
 * so any module can read shapes without knowing the constraint set. */
typedef struct tt_modes {
    int n;                  /* number of modes */
    int nnodes;
    double *omega;          /* rad/s */
    double *freq;           /* Hz */
    double *genmass;        /* generalised masses (1 when mass-normalised) */
    tt_mat *phi;            /* (6*nnodes) x n */
} tt_modes;

int tt_struct_modes(tt_struct *st, int n, tt_modes **out, tt_err *err);
void tt_modes_free(tt_modes *md);

/* Where an aerodynamic surface (or any point) is attached. */
typedef struct tt_attach {
    enum { TT_ATTACH_NONE = 0, TT_ATTACH_BEAM, TT_ATTACH_NODE } kind;
    int id;                 /* beam or node index */
} tt_attach;

/* Resolve a beam name ("fin") or a node name ("fin.tip", "fin.3"). */
int tt_struct_attach(const tt_struct *st, const char *name, tt_attach *at, tt_err *err);

/* Motion of material point p (global coordinates, undeformed) for mode j:
 * on a beam, p is carried by a rigid arm from its projection on the
 * elastic axis, interpolated with the beam's shape functions; on a node it
 * moves rigidly with the node; TT_ATTACH_NONE gives zero. */
int tt_modes_point(const tt_struct *st, const tt_modes *md, int j, tt_attach at,
                   const double p[3], double u[3], double theta[3], tt_err *err);

/* Second-order displacement psi_ij of point p when modes i and j act
 * together (rigid arm, beam foreshortening, torsion of off-axis fibres). */
int tt_modes_quadratic(const tt_struct *st, const tt_modes *md, int i, int j, tt_attach at,
                       const double p[3], double psi[3], tt_err *err);

#endif
