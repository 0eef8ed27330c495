/* Flutter solutions and their results. The result type is shared by every
 * method (DLM-based solvers here, the UVLM eigen-analysis in uvlm.c).
 * Owner: the flutter area (flutter.c, resolve.c, pk.c, kmethod.c, track.c,
 * theodorsen.c, atmos.c, l_flutter.c, lua/ttail/flutter.lua). */
#ifndef TT_FLUTTER_H
#define TT_FLUTTER_H

#include <complex.h>
#include "core/error.h"
#include "core/linalg.h"
#include "core/progress.h"
#include "core/qtab.h"

/* One tracked mode along the speed sweep. */
typedef struct tt_flutter_curve {
    double *V, *g, *f, *k;      /* speed [m/s], damping g = 2Re(p)/Im(p), Hz, k = omega bref/V */
    double complex *p;          /* root [rad/s] */
    int nvec;                   /* length of each eigenvector in vec (0: none kept) */
    double complex *vec;        /* nvec x nV eigenvectors (modal coordinates), or NULL */
} tt_flutter_curve;

typedef enum { TT_POINT_FLUTTER = 0, TT_POINT_DIVERGENCE } tt_point_kind;

typedef struct tt_flutter_point {
    double speed, frequency, k;
    int mode;                   /* 0-based tracked-mode index */
    tt_point_kind kind;
    int restabilising;          /* damping goes from + to - (hump mode ending) */
    int converged;              /* refinement met its tolerance */
    int unresolved;             /* TT_UNRESOLVED_* bits: k beyond what the mesh or table resolves */
    double rho;                 /* PKNL: the density at the point (0 for the other solvers) */
} tt_flutter_point;

/* Why a point is not resolved (ttail-methods(7) 6.11). */
enum { TT_UNRESOLVED_MESH = 1, TT_UNRESOLVED_TABLE = 2 };

typedef struct tt_flutter_result {
    char method[16], solver[16];
    char toggles[192];          /* "floor=on quadratic=off chordwise=on" */
    char mesh[128];             /* "fin 12x8, htp 24x8; wake 10 chords" */
    double rho, mach, bref;
    int nmodes, nV;             /* curves[nmodes], each with nV entries */
    double *rho_pt;             /* PKNL: the density of each of the nV points, else NULL */
    tt_flutter_curve *curves;
    int npoints;
    tt_flutter_point *points;
    int nonconverged;           /* curve entries whose root iteration did not converge */
    /* the resolved reduced frequencies (ttail-methods(7) 6.11; INFINITY: no limit) */
    double kmesh;               /* highest k the boxes resolve */
    double ktable;              /* highest tabulated k (beyond it Q is extrapolated) */
    double box_chord;           /* longest box chord [m] (0: no mesh; m:flutter takes the
                                   model's boxes' unless the method set it) */
    double bpw;                 /* boxes per wavelength of the criterion */
} tt_flutter_result;

tt_flutter_result *tt_flutter_result_alloc(int nmodes, int nV);
void tt_flutter_result_free(tt_flutter_result *r);
int tt_flutter_result_add_point(tt_flutter_result *r, const tt_flutter_point *pt, tt_err *err);
/* Give every curve room for nvec-long eigenvectors (zeroed). */
int tt_flutter_result_keep_vectors(tt_flutter_result *r, int nvec, tt_err *err);
/* The flutter onset a result reports (result_first.c): the lowest-speed
 * flutter point that is not a re-stabilisation and is resolved by the mesh
 * and the table (6.11); NULL when there is none. */
const tt_flutter_point *tt_flutter_result_first(const tt_flutter_result *r);
/* What leaves a point unresolved: "mesh", "table", "mesh and table";
 * NULL for a resolved one (unresolved = 0). */
const char *tt_flutter_unresolved_name(int unresolved);

/* ---- Resolved reduced frequencies (ttail-methods(7) 6.11) --------------- */

/* Boxes per wavelength V/f by default: MSC Nastran's guideline box chord
 * < 0.08 V/f_max. */
#define TT_FLUTTER_BOXES_PER_WAVELENGTH 12.5

/* The highest k = omega bref / V at which a box chord dx still fits bpw
 * times into the wavelength V/f: 2 pi bref / (bpw dx). */
double tt_flutter_mesh_kmax(double box_chord, double bref, double bpw);
/* The speed at which a root of circular frequency omega has k = kmax. */
double tt_flutter_resolved_speed(double omega, double bref, double kmax);
/* Records kmesh and ktable in r and marks every flutter point beyond them
 * (a divergence, k = 0, is always resolved). */
void tt_flutter_result_resolve(tt_flutter_result *r, double kmesh, double ktable);
/* The sweep's lowest speed V0 against the k ceiling kmax at the highest of
 * the n in-vacuo circular frequencies omega: below omega bref / kmax the
 * wake's wavelength is a small fraction of any box and the linearised
 * steady state and wake mean nothing; an error that says so. */
int tt_flutter_check_low_speed(const double *omega, int n, double bref, double V0, double kmax,
                               tt_err *err);

/* ---- Aerodynamics as a function of reduced frequency ------------------ */

/* Q(k) per unit dynamic pressure (force = q Q(k) xi), n x n, written into Q. */
typedef int (*tt_qfun)(void *ctx, double k, tt_cmat *Q, tt_err *err);

/* ---- The modal system and the solvers ----------------------------------- */

typedef enum {
    TT_SOLVER_PK = 0,           /* Nastran / Rodden p-k: Q split into stiffness and damping */
    TT_SOLVER_PKB,              /* British p-k (Hassig): Q kept whole, complex */
    TT_SOLVER_K,                /* K method (V-g): artificial structural damping */
    TT_SOLVER_KE,               /* Nastran KE */
    TT_SOLVER_G,                /* g method (Chen): first-order damping term in Q */
    TT_SOLVER_EIG,              /* the UVLM's own: roots of the coupled system (not tt_flutter_solve) */
    TT_SOLVER_PKNL,             /* Nastran PKNL: p-k at paired (density, speed) points, no looping */
    TT_SOLVER_COUNT
} tt_flutter_solver;

/* The solvers, one row each, indexed by tt_flutter_solver: the one table
 * of their names (ttail.solvers, the REPL, the man page read it). qtable:
 * 1 for a solver of tt_flutter_solve (a modal system with a Q table), 0
 * for a state-space method's own; ksweep: it sweeps reduced frequency
 * rather than speed; nastran: the FLUTTER card's name of it. Adding a
 * solver is its enum value, its row and its implementation. */
typedef struct tt_flutter_solver_spec {
    const char *name;
    const char *doc;
    int qtable, ksweep;
    const char *nastran;        /* its method of a Nastran FLUTTER card, or NULL */
} tt_flutter_solver_spec;
extern const tt_flutter_solver_spec tt_flutter_solvers[TT_SOLVER_COUNT];

/* Name <-> solver (the rows' names); -1 for an unknown name. */
int tt_flutter_solver_from_name(const char *name);
const char *tt_flutter_solver_name(int solver);
/* 1 for the methods that sweep reduced frequency (K, KE). */
int tt_flutter_solver_is_ksweep(int solver);

/* M xi'' + C xi' + (K + i KI) xi = q Q(k) xi. */
typedef struct tt_flutter_sys {
    int n;
    const tt_mat *M, *K;
    const tt_mat *C;            /* viscous damping, or NULL */
    const tt_mat *KI;           /* structural damping as imaginary stiffness, or NULL */
    double bref, rho, mach;
    const tt_qtab *tab;         /* aerodynamics from a table ... */
    tt_qfun fn;                 /* ... or from a function (used when tab is NULL) */
    void *ctx;
} tt_flutter_sys;

typedef struct tt_flutter_opts {
    int solver;                 /* tt_flutter_solver */
    const double *V;            /* speeds, ascending (p-k, g); range filter for K, KE;
                                   PKNL: the points' speeds, in the points' order */
    int nV;
    const double *rho_pt;       /* PKNL: the density of each point (nV), paired with V */
    int nksweep;                /* K, KE: reduced frequencies swept (default 200) */
    double klo, khi;            /* K, KE sweep range (0: from the aerodynamics and V) */
    double vtol;                /* relative speed tolerance of refined crossings (1e-4) */
    double ktol;                /* k iteration tolerance (1e-7, relative) */
    int maxit;                  /* root iterations (default 60) */
    double kceiling;            /* > 0: refuse speeds below the ceiling's (tt_flutter_check_low_speed) */
    tt_progress progress;       /* reported per speed or per k */
} tt_flutter_opts;

void tt_flutter_opts_init(tt_flutter_opts *o);

/* Solve the sweep, track the modes, locate and refine every crossing. */
int tt_flutter_solve(const tt_flutter_sys *sys, const tt_flutter_opts *o,
                     tt_flutter_result **out, tt_err *err);

/* Modal damping: per-mode zeta (damping ratio) or g (= 2 zeta), or Rayleigh
 * alpha M + beta K, made into a viscous matrix C or an imaginary stiffness KI
 * (structural). Mode i has omega_i = sqrt(K_ii/M_ii) (exact for modal M, K). */
typedef enum { TT_DAMP_NONE = 0, TT_DAMP_ZETA, TT_DAMP_G, TT_DAMP_RAYLEIGH } tt_damp_kind;
typedef struct tt_flutter_damping {
    tt_damp_kind kind;
    int nval;                   /* zeta or g values (the last repeats for further modes) */
    const double *val;
    double alpha, beta;
    int structural;             /* 1: complex stiffness, 0: viscous */
} tt_flutter_damping;
/* The damping ratio zeta of mode i, circular frequency omega (g = 2 zeta). */
double tt_flutter_damping_zeta(const tt_flutter_damping *d, int i, double omega);
/* Adds the damping to *C or *KI (allocated when NULL). */
int tt_flutter_damping_apply(const tt_flutter_damping *d, const tt_mat *M, const tt_mat *K,
                             tt_mat **C, tt_mat **KI, tt_err *err);

/* ---- Crossings of zero damping, shared by every method ---------------- */

/* Damping of a root p [rad/s] at speed V: g = 2 Re p / Im p; a real root
 * gets Nastran's 2 p bref / (V ln 2). */
double tt_flutter_root_damping(double complex p, double V, double bref);

/* A damping sign change between two sweep entries; g at round-off level
 * on both sides (an undamped mode untouched by the air) is not one. */
int tt_flutter_crosses(double ga, double gb);

/* A crossing is a divergence (aperiodic) when the root's frequency is below
 * this fraction of its mode's in-vacuo frequency: iterated roots (the UVLM's
 * Newton) approach the real axis only to their tolerance, while flutter
 * frequencies are of the order of the in-vacuo ones. */
#define TT_FLUTTER_DIVERGENCE_RATIO 1e-3
int tt_flutter_is_divergence(double complex p, double omega0);

/* One end of a bracket of g = 0: the refined variable x (speed or reduced
 * frequency), the damping g there and the speed V. */
typedef struct tt_flutter_end { double x, g, V; } tt_flutter_end;

/* What the refinement asks of a method: solve at x (t: its place between
 * the ends, 0 at a, 1 at b, for interpolated starting guesses) giving g and
 * V, keeping the root as the trial; keep() makes the last trial end a
 * (end = 0) or b (end = 1). */
typedef struct tt_flutter_refine {
    int (*solve)(void *ctx, double x, double t, double *g, double *V, tt_err *err);
    void (*keep)(void *ctx, int end);
    void *ctx;
    double vtol;                /* relative speed tolerance of the bracket */
} tt_flutter_refine;

/* Illinois false position on g(x) between ends of opposite sign until the
 * ends' speeds agree to vtol, then a secant step solved once more: the
 * trial then holds the root at *x. *converged: the bracket closed and the
 * jump of g across it shrank (a jump that does not is a branch switch). */
int tt_flutter_refine_root(const tt_flutter_refine *rf, tt_flutter_end a, tt_flutter_end b,
                           double *x, int *converged, tt_err *err);

/* ---- Helpers ------------------------------------------------------------ */

/* Theodorsen's C(k) = H1(k) / (H1(k) + i H0(k)), Hankel functions of the
 * second kind; C(0) = 1. */
double complex tt_theodorsen(double k);

/* International Standard Atmosphere (ICAO 1993) to 86 km geopotential. */
typedef struct tt_isa { double rho, T, p, a; } tt_isa;
int tt_isa_eval(double h, tt_isa *out, tt_err *err);

#endif
