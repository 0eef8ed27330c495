/* The uvlm area's internals, shared by its files and by the white-box C
 * tests (tests/c/test_uvlm*.c), included by no other area: the lattice's
 * segments and geometry, the Biot-Savart sums, the steady solution, the
 * linearisation and the rigid lattice's time march. The public interface
 * (what the bindings and the areas above call) is uvlm.h and uvlm_model.h.
 * Owner: the uvlm area. */
#ifndef TT_UVLM_PRIV_H
#define TT_UVLM_PRIV_H

#include "uvlm.h"

/* The lattice's circulations are point values (ttail-methods(7) 5.2): a
 * ring's circulation is the sheet's circulation at its collocation point
 * and each segment carries the vorticity of the box-long interval centred
 * on it. The trailing-edge segment, a quarter box behind the edge, then has
 * a quarter of its interval on the surface, and the last ring of each
 * strip, with its chordwise segments, which reach a quarter box beyond the
 * edge, three quarters: the surface's shares of their loads (the
 * Kutta-Joukowski force of a segment, the dGamma/dt load of a ring). */
#define TT_UVLM_TE_SHARE 0.25
#define TT_UVLM_LAST_SHARE 0.75

/* A vortex segment va -> vb of the lattice and the rings whose circulation
 * it carries, with their signs: ring[q] >= 0 is a bound ring, -1 - t the
 * first wake row of strip t. */
typedef struct tt_uvlm_seg {
    int va, vb, nring;
    int surf;               /* surface the segment belongs to */
    double share;           /* the surface's share of its load (TT_UVLM_TE_SHARE,
                               TT_UVLM_LAST_SHARE or 1; always 1 without te_share) */
    int ring[2];
    double sign[2];
} tt_uvlm_seg;

/* ---- lattice ---------------------------------------------------------- */

/* The bound ring count K, the wake ring count Kw and the strip count the
 * lattice of these surfaces would have, as doubles, without building it:
 * for a memory estimate before anything is allocated. */
void tt_uvlm_lattice_size(const tt_surface *const *surf, int nsurf, const tt_uvlm_opts *o,
                          double *K, double *Kw, double *nstrip);
/* Build the lattice. incidence[i] (deg, may be NULL) turns surface i about
 * its pivot as o->junction says: flat, only its onset-flow normals turn;
 * extend, it turns and surfaces whose side edge met it are extended to
 * meet it again; exact, it turns alone and the junction pairs (surfaces
 * that touched at zero incidence) may overlap there. Rejects wakes under
 * two chords and surfaces that cross each other (the message names both). */
int tt_uvlm_lattice_build(const tt_surface *const *surf, int nsurf, const double *incidence,
                          const tt_uvlm_opts *o, tt_uvlm_lattice **out, tt_err *err);
void tt_uvlm_lattice_free(tt_uvlm_lattice *lat);
int tt_uvlm_nwake(const tt_uvlm_lattice *lat);     /* mw * nstrip */
int tt_uvlm_te_ring(const tt_uvlm_lattice *lat, int t);   /* trailing ring of strip t */
/* Corner vertex indices of bound ring r. */
void tt_uvlm_ring_corners(const tt_uvlm_lattice *lat, int r, int c[4]);
/* Corner points of wake ring (row m, global strip t) for steady vertices zeta. */
void tt_uvlm_wake_ring(const tt_uvlm_lattice *lat, const double *zeta, int m, int t, double q[4][3]);
/* Collocation point (ring centre), unit normal and area of bound ring r. */
void tt_uvlm_ring_geom(const tt_uvlm_lattice *lat, const double *zeta, int r, double c[3],
                       double n[3], double *area);
/* Surface of bound ring r, and of the wake strip t. */
int tt_uvlm_ring_surf(const tt_uvlm_lattice *lat, int r);
int tt_uvlm_strip_surf(const tt_uvlm_lattice *lat, int t);
/* Normal n of a ring of surface s as the onset flow sees it (nrot n). */
void tt_uvlm_onset_normal(const tt_uvlm_lattice *lat, int s, const double n[3], double nb[3]);
/* Core radius for the velocity that surface src induces on surface dst:
 * the lattice's cut-off core, or, between the surfaces of an exact
 * junction, minus the smooth core radius (tt_uvlm_polygon_vel). dst < 0:
 * a point of no surface. */
double tt_uvlm_pair_core(const tt_uvlm_lattice *lat, int src, int dst);
/* Circulation of segment g for bound circulations gamma, the wake carrying
 * the trailing-edge circulation (so the trailing edge itself carries none). */
double tt_uvlm_seg_gamma(const tt_uvlm_lattice *lat, const tt_uvlm_seg *g, const double *gamma);
/* The surface's share of the dGamma/dt load of bound ring r:
 * TT_UVLM_LAST_SHARE in the last row, else 1 (always 1 without te_share). */
double tt_uvlm_ring_share(const tt_uvlm_lattice *lat, int r);
/* Midpoint and vector vb - va of segment g for vertices zeta. */
void tt_uvlm_seg_geom(const tt_uvlm_seg *g, const double *zeta, double mid[3], double l[3]);

/* ---- Biot-Savart ------------------------------------------------------ */

/* Velocity of a closed unit-circulation polygon (corners q in circulation
 * order), floor image included; adds to u. core > 0: points within core of
 * a segment get nothing from it (tt_biot_segment); core < 0: the smooth
 * algebraic core of radius -core, h^2 / (h^2 + rc^2) times the velocity at
 * distance h from the segment's line, finite everywhere. */
void tt_uvlm_polygon_vel(const double (*q)[3], int nq, const double p[3], double core, int floor,
                         double u[3]);
/* Velocity of a unit ring (corners q in circulation order), floor image included. */
void tt_uvlm_ring_vel(const double q[4][3], const double p[3], double core, int floor, double u[3]);
/* Normal-wash AICs at the collocation points: A0 (K x K) of the bound
 * rings, A0w (K x mw*nstrip) of the wake rings (column m*nstrip + t). */
int tt_uvlm_aic(const tt_uvlm_lattice *lat, tt_mat **A0, tt_mat **A0w, tt_err *err);

/* ---- steady state ----------------------------------------------------- */

/* Steady circulation (wake rows all carry the trailing-edge circulation)
 * and the Kutta-Joukowski vertex forces. */
int tt_uvlm_steady_solve(const tt_uvlm_lattice *lat, const tt_mat *A0, const tt_mat *A0w,
                         tt_uvlm_steady **out, tt_err *err);
void tt_uvlm_steady_free(tt_uvlm_steady *s);
/* The steady matrix: A0 with the wake columns of each strip added to its
 * trailing-edge ring's column (a new matrix, NULL when out of memory). */
tt_mat *tt_uvlm_steady_matrix(const tt_uvlm_lattice *lat, const tt_mat *A0, const tt_mat *A0w);
/* The steady state from the inverse Si of the steady matrix. */
int tt_uvlm_steady_from_inverse(const tt_uvlm_lattice *lat, const tt_mat *Si, tt_uvlm_steady **out,
                                tt_err *err);
/* Quasi-steady Kutta-Joukowski vertex forces (rho = 1) for circulation
 * gamma on the lattice with vertices zeta, steady wake, free stream uinf.
 * fseg: workspace of 3 * lat->nseg doubles (the segment forces, computed
 * in parallel and summed at the vertices in segment order). */
void tt_uvlm_kj_forces(const tt_uvlm_lattice *lat, const double *zeta, const double *gamma,
                       double *fseg, double *f);
/* Total velocity (free stream + bound rings + steady wake) at p, a point
 * of surface dst (-1: of none; selects the core, tt_uvlm_pair_core). */
void tt_uvlm_steady_vel(const tt_uvlm_lattice *lat, const double *zeta, const double *gamma,
                        const double p[3], int dst, double u[3]);

/* ---- modes at the lattice --------------------------------------------- */

tt_uvlm_modal *tt_uvlm_modal_alloc(int n, int nv, int quadratic);
void tt_uvlm_modal_free(tt_uvlm_modal *md);

/* ---- linear model ----------------------------------------------------- */

/* reuse, when not NULL, is a part built for the same lattice geometry and
 * options (other modes): its matrices of the geometry alone (A0, A0w, A0i,
 * Si, XY) are taken from it, set to NULL there, instead of computed. */
int tt_uvlm_geo_build(const tt_uvlm_lattice *lat, const struct tt_uvlm_modal *md, const tt_uvlm_opts *o,
                      tt_uvlm_geo *reuse, tt_uvlm_geo **out, tt_err *err);
void tt_uvlm_geo_free(tt_uvlm_geo *G);

int tt_uvlm_linearise(const tt_uvlm_lattice *lat, const tt_uvlm_modal *md, const tt_uvlm_opts *o,
                      tt_uvlm_sys **out, tt_err *err);
/* The same on a geometric part G built for this lattice's geometry, modes
 * and chordwise option (borrowed: it must outlive the system). */
int tt_uvlm_linearise_geo(const tt_uvlm_lattice *lat, const tt_uvlm_modal *md, const tt_uvlm_opts *o,
                          const tt_uvlm_geo *G, tt_uvlm_sys **out, tt_err *err);
void tt_uvlm_sys_free(tt_uvlm_sys *s);

/* ---- time marching of the rigid lattice -------------------------------- */

/* March the rigid lattice in time for a step normal wash w (K values, per
 * unit V, applied from step 1): total normal force coefficient per step
 * (sum of vertex forces along dir, rho = V = 1). */
int tt_uvlm_march_step(const tt_uvlm_lattice *lat, const tt_mat *A0, const tt_mat *A0w,
                       const double *w, int order, int nsteps, const double dir[3],
                       const int *rings, int nrings, double *F, tt_err *err);

#endif
