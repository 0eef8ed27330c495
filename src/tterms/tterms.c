/* T-tail terms of the loaded equilibrium on top of the standard DLM
 * (physics.md §2.2 and §3.2, both unconfirmed reconstructions).
 *
 * Common ingredients: the steady VLM at the requested incidences/aoa per
 * unit dynamic pressure gives dcp0 per box; everything else lives on the
 * boxes without incidence and aoa (the small-angle frame of the DLM, in
 * which the paper's standard DLM gives one flutter speed for every
 * incidence): the DLM part is exactly m:gaf at zero incidence, the steady
 * box loads are F0_p = dcp0 A n at the 1/4-chord load points, the
 * horseshoe circulations gamma0 = Gamma0/U = dcp0 dx/2; the chordwise
 * vortex segments run along the strip edges between consecutive bound
 * vortices (and from the last one to the trailing edge), carrying the
 * summed gamma0 of the upstream boxes of their strip (the wake beyond the
 * trailing edge is force-free and carries no load). The steady induced
 * velocity v0 comes from the horseshoes with their legs along the strip
 * edges, so the chordwise segments lie on the legs. Per unit q,
 * Kutta-Joukowski reads f = 2 gamma (V/U x l).
 *
 * AiM = Q_DLM + Q_TT with
 *   (1) tilting of the steady box loads: theta_i(l_p) x F0_p (real);
 *   (2) fore-aft velocity changing the dynamic pressure of the loaded boxes:
 *       dF = F0 cv (-i k/bref u_x), cv = 2 by default (q ~ V^2: one unit
 *       from Kutta-Joukowski with frozen circulation, one from the
 *       circulation adapting to the slower relative flow);
 *   (3) sideslip on the loaded surfaces: Kutta-Joukowski force on the
 *       chordwise segments from the in-plane velocity across the segment
 *       and the rotation about the box normal (yaw), its component along
 *       the normal only (the lift-dependent rolling moment; the dihedral
 *       effect is already in the DLM);
 *   (4) quadratic modes (toggle): sum_p F0_p . psi_ij(l_p).
 *   Not included: static aeroelastic change of dihedral (physics.md §3.2 4).
 *
 * CSIR = DLM AIC with the enhanced boundary condition and loads:
 *   boundary condition at the control points: the standard DLM normalwash,
 *   -w0 u_x' (the steady normal flow w0 of the inclined surface scales with
 *   the relative airspeed: the circulation part of the fore-aft term)
 *   plus v0.(theta x n) (rotation in the steady induced flow, all three
 *   components of the horseshoe velocity) plus ((grad v0) u).n (control
 *   point moving through the non-uniform steady flow) plus the change of v0
 *   at the control point when the steady horseshoes move with the mode
 *   (geometric AIC change times Gamma0, physics.md §4.6 item 4: without it
 *   a rigid rotation of a loaded surface is not load-neutral);
 *   loads: the DLM pressure load q dcp A n of the enhanced dcp, plus on every
 *   bound and chordwise segment 2 dgamma (v0 x l), 2 gamma0 ((x + v0) x
 *   (theta x l)) and 2 gamma0 (dV x l) with dV = -i k/bref u + dv_induced +
 *   the change of v0 at the segment when it and the steady horseshoes move
 *   with the mode (gradient and geometric terms together, so that the
 *   segment's own bound vortex moves with it); dv_induced is the velocity of
 *   the circulation change dgamma through quasi-steady horseshoes (the
 *   unsteady wake's own lag is not in it); quadratic modes (toggle) as (4).
 *   Not included: geometric changes of the unsteady (DLM) part of the AIC.
 *
 * chordwise = 0 drops the x components of every added force (including F0
 * in the quadratic term); the DLM part is untouched. The steady induced
 * velocity v0 is incompressible Biot-Savart (Mach enters through the DLM
 * and the Prandtl-Glauert steady solution). Everything added is
 * proportional to the steady load, so at zero load Q is the DLM's. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/biot.h"
#include "core/vec3.h"
#include "aero/aero.h"
#include "tterms.h"
#include "core/model.h"

#define FOUR_PI (4 * 3.14159265358979323846)
#define CUTOFF 1e-5     /* field points this close to a vortex line get nothing from it */

void tt_tterms_opts_init(tt_tterms_opts *o)
{
    o->method = TT_TTERMS_CSIR;
    o->quadratic = 1;
    o->chordwise = 1;
    o->cv = 2;
}

/* ---- steady induced velocity ----------------------------------------------- */

/* Unit-circulation velocity at p of the semi-infinite line from a along
 * the unit vector e. */
static void leg_vel(const double a[3], const double e[3], const double p[3], double v[3])
{
    double r[3], c[3];
    tt_v3_sub(p, a, r);
    tt_v3_cross(e, r, c);
    double h2 = tt_v3_dot(c, c), l = sqrt(tt_v3_dot(r, r));
    if (h2 < CUTOFF * CUTOFF) { v[0] = v[1] = v[2] = 0; return; }
    double f = (1 + tt_v3_dot(e, r) / l) / (FOUR_PI * h2);
    for (int d = 0; d < 3; d++) v[d] = f * c[d];
}

/* Is p0 on the line of the segment a -> b, or of the leg from a along e? */
static int on_segment_line(const double a[3], const double b[3], const double p0[3])
{
    double r0[3], r1[3], c[3];
    tt_v3_sub(b, a, r0); tt_v3_sub(p0, a, r1);
    tt_v3_cross(r1, r0, c);
    return tt_v3_dot(c, c) < CUTOFF * CUTOFF * tt_v3_dot(r0, r0);
}
static int on_leg_line(const double a[3], const double e[3], const double p0[3])
{
    double r[3], c[3];
    tt_v3_sub(p0, a, r);
    tt_v3_cross(e, r, c);
    return tt_v3_dot(c, c) < CUTOFF * CUTOFF;
}

/* Unit chordwise direction of box s's left (side 0) or right (side 1) edge. */
static void edge_dir(const tt_boxes *b, int s, int side, double e[3])
{
    const double (*c)[3] = (const double (*)[3])b->corner[s];
    tt_v3_sub(side ? c[2] : c[1], side ? c[3] : c[0], e);
    double l = sqrt(tt_v3_dot(e, e));
    for (int d = 0; d < 3; d++) e[d] /= l;
}

/* Bound ends and leg directions of the steady horseshoes: the boxes' own
 * (legs NULL: along the strip edges) or displaced by a mode. */
typedef struct horseshoes {
    const double (*P1)[3], (*P3)[3];
    const double (*EL)[3], (*ER)[3];
} horseshoes;

/* v0/U at p of the steady horseshoes h on the boxes b (gamma0 = Gamma0/U),
 * legs along the chord of their strip edge (the small-angle wake, as the
 * DLM has it): they stay on the lines of the chordwise segments, and turn
 * with the surface when the lattice moves with a mode. Floor images are
 * reflected in z = 0 with the sides swapped. When p0 is given, vortex lines
 * of b that pass through p0 are left out (a segment's own vortex and those
 * collinear with it: cut off there, and so is the change of their velocity
 * when p moves with them). */
static void hs_field(const tt_boxes *b, const horseshoes *h, const double *g0, int floor,
                     const double p[3], const double *p0, double v[3])
{
    v[0] = v[1] = v[2] = 0;
    for (int s = 0; s < b->n; s++) {
        if (g0[s] == 0) continue;
        double eL[3], eR[3], eL0[3], eR0[3];
        edge_dir(b, s, 0, eL0);
        edge_dir(b, s, 1, eR0);
        memcpy(eL, h->EL ? h->EL[s] : eL0, sizeof eL);
        memcpy(eR, h->ER ? h->ER[s] : eR0, sizeof eR);
        for (int im = 0; im <= (floor ? 1 : 0); im++) {
            double A[3], B[3], A0[3], B0[3], eA[3], eB[3], eA0[3], eB0[3], w[3];
            memcpy(A, im ? h->P3[s] : h->P1[s], sizeof A);
            memcpy(B, im ? h->P1[s] : h->P3[s], sizeof B);
            memcpy(A0, im ? b->P3[s] : b->P1[s], sizeof A0);
            memcpy(B0, im ? b->P1[s] : b->P3[s], sizeof B0);
            memcpy(eA, im ? eR : eL, sizeof eA);
            memcpy(eB, im ? eL : eR, sizeof eB);
            memcpy(eA0, im ? eR0 : eL0, sizeof eA);
            memcpy(eB0, im ? eL0 : eR0, sizeof eB);
            if (im) {
                A[2] = -A[2]; B[2] = -B[2]; A0[2] = -A0[2]; B0[2] = -B0[2];
                eA[2] = -eA[2]; eB[2] = -eB[2]; eA0[2] = -eA0[2]; eB0[2] = -eB0[2];
            }
            if (!p0 || !on_segment_line(A0, B0, p0)) {
                w[0] = w[1] = w[2] = 0;
                tt_biot_segment(A, B, p, CUTOFF, w);
                for (int d = 0; d < 3; d++) v[d] += g0[s] * w[d];
            }
            /* in from infinity to A, out from B */
            if (!p0 || !on_leg_line(A0, eA0, p0)) {
                leg_vel(A, eA, p, w);
                for (int d = 0; d < 3; d++) v[d] -= g0[s] * w[d];
            }
            if (!p0 || !on_leg_line(B0, eB0, p0)) {
                leg_vel(B, eB, p, w);
                for (int d = 0; d < 3; d++) v[d] += g0[s] * w[d];
            }
        }
    }
}

static void v0_at(const tt_boxes *b, const double *g0, int floor, const double p[3], double v[3])
{
    horseshoes own = { (const double (*)[3])b->P1, (const double (*)[3])b->P3, NULL, NULL };
    hs_field(b, &own, g0, floor, p, NULL, v);
}

/* ---- the loaded equilibrium and the kinematics ------------------------------- */

typedef struct equilibrium {
    int nbox, nmodes, nseg;
    tt_steady *steady;      /* steady VLM at q = 1 at the incidences (owns its boxes) */
    tt_boxes *boxes;        /* the boxes without incidence and aoa: every term lives here */
    tt_boxmodes *bm;
    double *block;          /* one allocation holding every array below */
    double (*F0)[3];        /* steady box loads dcp0 A n, per unit q */
    double (*free_stream)[3];   /* free stream / U in body axes (aoa), per box */
    double (*dN)[3];        /* normal with the incidences (not aoa) minus the box normal */
    double *g0;             /* gamma0 per box */
    /* chordwise segments: 2 per box, left (2p) and right (2p+1) strip edge
     * from its bound vortex to the next one (or the trailing edge) */
    double (*seg_l)[3];     /* segment vector along the vortex */
    double (*seg_mid)[3];
    double *seg_g0;         /* summed gamma0 of the strip's horseshoes up to the box */
    double (*seg_u)[3], (*seg_theta)[3];    /* motion at the midpoints [(mode*nseg + seg)] */
    double (*v0_ctrl)[3], (*v0_load)[3], (*v0_seg)[3];   /* v0/U at control, load, segment points */
    double *dw;             /* CSIR: added normalwash, nbox x nmodes column-major */
    /* CSIR: change of v0 at the load and segment points when the points
     * and the steady horseshoes move with mode h [(h*nbox + p)], [(h*nseg + g)],
     * and the unit-circulation horseshoe velocities there [(e*nbox + s)*3 + d] */
    double (*dv0_load)[3], (*dv0_seg)[3];
    double *unit_load, *unit_seg;
} equilibrium;

static void equilibrium_free(equilibrium *eq)
{
    tt_steady_free(eq->steady);
    tt_boxes_free(eq->boxes);
    tt_boxmodes_free(eq->bm);
    free(eq->block);
}

/* Next n doubles of the block. */
static double *carve(double **p, size_t n)
{
    double *r = *p;
    *p += n;
    return r;
}

/* The arrays of eq in one zero-filled block (the CSIR ones only for csir). */
static int equilibrium_alloc(equilibrium *eq, int csir)
{
    size_t n = (size_t)eq->nbox, ns = (size_t)eq->nseg, nm = (size_t)eq->nmodes;
    size_t total = n * (1 + 3 * 6 + nm) + ns * (3 * 3 + 1 + 6 * nm);
    if (csir) total += 3 * nm * (n + ns) + 3 * n * (n + ns);
    double *p = eq->block = calloc(total, sizeof(double));
    if (!p) return 0;
    eq->F0 = (double (*)[3])carve(&p, 3 * n);
    eq->free_stream = (double (*)[3])carve(&p, 3 * n);
    eq->dN = (double (*)[3])carve(&p, 3 * n);
    eq->g0 = carve(&p, n);
    eq->v0_ctrl = (double (*)[3])carve(&p, 3 * n);
    eq->v0_load = (double (*)[3])carve(&p, 3 * n);
    eq->dw = carve(&p, n * nm);
    eq->seg_l = (double (*)[3])carve(&p, 3 * ns);
    eq->seg_mid = (double (*)[3])carve(&p, 3 * ns);
    eq->v0_seg = (double (*)[3])carve(&p, 3 * ns);
    eq->seg_g0 = carve(&p, ns);
    eq->seg_u = (double (*)[3])carve(&p, 3 * ns * nm);
    eq->seg_theta = (double (*)[3])carve(&p, 3 * ns * nm);
    if (!csir) return 1;
    eq->dv0_load = (double (*)[3])carve(&p, 3 * n * nm);
    eq->dv0_seg = (double (*)[3])carve(&p, 3 * ns * nm);
    eq->unit_load = carve(&p, 3 * n * n);
    eq->unit_seg = carve(&p, 3 * ns * n);
    return 1;
}

/* Steady VLM at the incidences, the boxes without incidence and aoa with
 * the modes on them, and the arrays. */
static int equilibrium_open(const tt_model *m, const tt_modes *md, int nm, const tt_aero_opts *o,
                            int csir, equilibrium *eq, tt_err *err)
{
    tt_aero_opts flat = *o;
    flat.aoa = 0;
    flat.nincidence = 0;
    flat.incidence = NULL;
    if (tt_aero_resolve(m->aero, m->st, err) || tt_vlm_steady(m->aero, o, 1, 2, &eq->steady, err) ||
        tt_aero_boxes(m->aero, &flat, &eq->boxes, err))
        return err->code;
    eq->nbox = eq->boxes->n;
    eq->nmodes = nm;
    eq->nseg = 2 * eq->nbox;
    if (tt_aero_spline(m->aero, m->st, eq->boxes, md, nm, &eq->bm, err)) return err->code;
    if (!equilibrium_alloc(eq, csir)) return TT_ERR(err, TT_ENOMEM, "out of memory");
    return TT_OK;
}

/* Steady loads and horseshoe circulations; the free stream in body axes:
 * the aoa turns the whole model (the structure with it), so in the frame
 * of the boxes without aoa it comes at (cos a, 0, sin a), along the fin's
 * span as well. An incidence turns a surface on the structure: the free
 * stream stays along x, the surface normal differs from the boxes' by dN
 * (used in the boundary condition). */
static int steady_flow(const tt_model *m, const tt_aero_opts *o, equilibrium *eq, tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    for (int p = 0; p < eq->nbox; p++) {
        eq->g0[p] = eq->steady->dcp[p] * b->dx[p] / 2;
        for (int d = 0; d < 3; d++) eq->F0[p][d] = eq->steady->dcp[p] * b->area[p] * b->normal[p][d];
    }
    tt_boxes *bi = NULL;
    tt_aero_opts inc = *o;
    inc.aoa = 0;
    if (tt_aero_boxes(m->aero, &inc, &bi, err)) return err->code;
    double a = o->aoa * 3.14159265358979323846 / 180;
    for (int p = 0; p < eq->nbox; p++)
        for (int d = 0; d < 3; d++) {
            eq->free_stream[p][d] = d == 0 ? cos(a) : d == 2 ? sin(a) : 0;
            eq->dN[p][d] = bi->normal[p][d] - b->normal[p][d];
        }
    tt_boxes_free(bi);
    return TT_OK;
}

/* The strip edges between consecutive bound vortices (the last one to the
 * trailing edge), on the lines of the horseshoe legs. */
static void chordwise_segments(equilibrium *eq)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox;
    for (int p = 0; p < n; p++) {
        int last = p + 1 >= n || b->surf[p + 1] != b->surf[p] || b->strip[p + 1] != b->strip[p];
        const double *eL = last ? b->corner[p][1] : b->P1[p + 1];
        const double *eR = last ? b->corner[p][2] : b->P3[p + 1];
        /* left edge: the vortex runs upstream into P1; right edge: downstream from P3 */
        tt_v3_sub(b->P1[p], eL, eq->seg_l[2 * p]);
        tt_v3_sub(eR, b->P3[p], eq->seg_l[2 * p + 1]);
        double sum = eq->g0[p] + (b->row[p] > 0 ? eq->seg_g0[2 * (p - 1)] : 0);
        eq->seg_g0[2 * p] = eq->seg_g0[2 * p + 1] = sum;
        for (int d = 0; d < 3; d++) {
            eq->seg_mid[2 * p][d] = 0.5 * (b->P1[p][d] + eL[d]);
            eq->seg_mid[2 * p + 1][d] = 0.5 * (b->P3[p][d] + eR[d]);
        }
    }
}

/* Modal motion at the segment midpoints, and v0 at the control, load and
 * segment points. */
static int segment_motion(const tt_model *m, const tt_modes *md, const tt_aero_opts *o,
                          equilibrium *eq, tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    size_t ns = (size_t)eq->nseg;
    for (int h = 0; h < eq->nmodes; h++)
        for (int g = 0; g < eq->nseg; g++) {
            tt_attach at = tt_aero_surface(m->aero, b->surf[g / 2])->attach;
            size_t i = (size_t)h * ns + g;
            if (at.kind != TT_ATTACH_NONE &&
                tt_modes_point(m->st, md, h, at, eq->seg_mid[g], eq->seg_u[i], eq->seg_theta[i], err))
                return err->code;
        }
    for (int p = 0; p < eq->nbox; p++) {
        v0_at(b, eq->g0, o->floor, b->ctrl[p], eq->v0_ctrl[p]);
        v0_at(b, eq->g0, o->floor, b->load[p], eq->v0_load[p]);
    }
    for (int g = 0; g < eq->nseg; g++) v0_at(b, eq->g0, o->floor, eq->seg_mid[g], eq->v0_seg[g]);
    return TT_OK;
}

/* CSIR: velocity of each unit-circulation horseshoe at the load and segment points. */
static int unit_velocities(const tt_aero_opts *o, equilibrium *eq, tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox;
    double *one = calloc((size_t)n, sizeof *one);
    if (!one) return TT_ERR(err, TT_ENOMEM, "out of memory");
    horseshoes own = { (const double (*)[3])b->P1, (const double (*)[3])b->P3, NULL, NULL };
    for (int s = 0; s < n; s++) {
        one[s] = 1;
        for (int e = 0; e < n; e++)
            hs_field(b, &own, one, o->floor, b->load[e], NULL, eq->unit_load + ((size_t)e * n + s) * 3);
        for (int g = 0; g < eq->nseg; g++)
            hs_field(b, &own, one, o->floor, eq->seg_mid[g], NULL, eq->unit_seg + ((size_t)g * n + s) * 3);
        one[s] = 0;
    }
    free(one);
    return TT_OK;
}

/* The steady horseshoes carried by mode h by +hg and -hg: bound ends
 * displaced, the legs turned with the surface (they lie in its plane).
 * pts: 8 nbox points for the two. */
static int move_horseshoes(const tt_model *m, const tt_modes *md, const equilibrium *eq, int h,
                           double hg, double (*pts)[3], horseshoes hs[2], tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox;
    for (int q = 0; q < 2; q++) {
        hs[q].P1 = (const double (*)[3])(pts + (4 * q) * n);
        hs[q].P3 = (const double (*)[3])(pts + (4 * q + 1) * n);
        hs[q].EL = (const double (*)[3])(pts + (4 * q + 2) * n);
        hs[q].ER = (const double (*)[3])(pts + (4 * q + 3) * n);
    }
    for (int p = 0; p < n; p++) {
        tt_attach at = tt_aero_surface(m->aero, b->surf[p])->attach;
        double u1[3] = { 0, 0, 0 }, u3[3] = { 0, 0, 0 }, t1[3] = { 0, 0, 0 }, t3[3] = { 0, 0, 0 };
        if (at.kind != TT_ATTACH_NONE &&
            (tt_modes_point(m->st, md, h, at, b->P1[p], u1, t1, err) ||
             tt_modes_point(m->st, md, h, at, b->P3[p], u3, t3, err)))
            return err->code;
        double eL[3], eR[3], tL[3], tR[3];
        edge_dir(b, p, 0, eL);
        edge_dir(b, p, 1, eR);
        tt_v3_cross(t1, eL, tL);
        tt_v3_cross(t3, eR, tR);
        for (int q = 0; q < 2; q++) {
            double e = q ? -hg : hg;
            double *P1 = pts[4 * q * n + p], *P3 = pts[(4 * q + 1) * n + p];
            double *EL = pts[(4 * q + 2) * n + p], *ER = pts[(4 * q + 3) * n + p];
            for (int d = 0; d < 3; d++) {
                P1[d] = b->P1[p][d] + e * u1[d];
                P3[d] = b->P3[p][d] + e * u3[d];
                EL[d] = eL[d] + e * tL[d];
                ER[d] = eR[d] + e * tR[d];
            }
        }
    }
    return TT_OK;
}

/* Central difference of v0 at x moving by u (NULL: fixed) while the
 * horseshoes move as hs[0] (+hg) and hs[1] (-hg); p0 as for hs_field. */
static void dv0_moving(const equilibrium *eq, const horseshoes hs[2], int floor, double hg,
                       const double x[3], const double *u, const double *p0, double dv[3])
{
    double xq[2][3], v[2][3];
    for (int q = 0; q < 2; q++) {
        for (int d = 0; d < 3; d++) xq[q][d] = u ? x[d] + (q ? -hg : hg) * u[d] : x[d];
        hs_field(eq->boxes, &hs[q], eq->g0, floor, xq[q], p0, v[q]);
    }
    for (int d = 0; d < 3; d++) dv[d] = (v[0][d] - v[1][d]) / (2 * hg);
}

/* CSIR: the change of v0 when the steady horseshoes move with each mode:
 * at the fixed control points (normalwash dw) and at the load and segment
 * points moving with the mode as well (dv0_load, dv0_seg). */
static int moving_horseshoes(const tt_model *m, const tt_modes *md, const tt_aero_opts *o,
                             equilibrium *eq, tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox, rc = TT_OK;
    size_t ns = (size_t)eq->nseg;
    const double hg = 1e-3;
    double (*pts)[3] = malloc(8 * (size_t)n * sizeof *pts);
    if (!pts) return TT_ERR(err, TT_ENOMEM, "out of memory");
    for (int h = 0; h < eq->nmodes && !rc; h++) {
        horseshoes hs[2];
        if ((rc = move_horseshoes(m, md, eq, h, hg, pts, hs, err))) break;
        for (int p = 0; p < n; p++) {
            double dv[3];
            dv0_moving(eq, hs, o->floor, hg, b->ctrl[p], NULL, NULL, dv);
            eq->dw[(size_t)h * n + p] = tt_v3_dot(b->normal[p], dv);
        }
        for (int p = 0; p < n; p++)
            dv0_moving(eq, hs, o->floor, hg, b->load[p], eq->bm->ul[(size_t)h * n + p], b->load[p],
                       eq->dv0_load[(size_t)h * n + p]);
        for (int g = 0; g < eq->nseg; g++)
            dv0_moving(eq, hs, o->floor, hg, eq->seg_mid[g], eq->seg_u[(size_t)h * ns + g], eq->seg_mid[g],
                       eq->dv0_seg[(size_t)h * ns + g]);
    }
    free(pts);
    return rc;
}

/* CSIR, enhanced boundary condition: dw += (v0 + V - x).(theta x n) +
 * ((grad v0) u).n, the gradient by central differences at the control points. */
static void enhanced_bc(const tt_aero_opts *o, equilibrium *eq)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox;
    for (int p = 0; p < n; p++) {
        double G[3][3], hd = 1e-4 * fabs(b->dx[p]);
        for (int e = 0; e < 3; e++) {
            double xp[3], xm[3], vp[3], vm[3];
            memcpy(xp, b->ctrl[p], sizeof xp);
            memcpy(xm, b->ctrl[p], sizeof xm);
            xp[e] += hd;
            xm[e] -= hd;
            v0_at(b, eq->g0, o->floor, xp, vp);
            v0_at(b, eq->g0, o->floor, xm, vm);
            for (int d = 0; d < 3; d++) G[d][e] = (vp[d] - vm[d]) / (2 * hd);
        }
        const double *N = b->normal[p];
        for (int h = 0; h < eq->nmodes; h++) {
            size_t i = (size_t)h * n + p;
            const double *u = eq->bm->uj[i], *t = eq->bm->tj[i];
            double tn[3];
            tt_v3_cross(t, N, tn);
            /* the steady flow beyond U x: induced, and the free stream's own
             * components in the surface's axes (aoa: along the fin's span) */
            const double *v0 = eq->v0_ctrl[p], *vi = eq->free_stream[p];
            double V[3] = { v0[0] + vi[0] - 1, v0[1] + vi[1], v0[2] + vi[2] };
            double w = tt_v3_dot(V, tn);
            for (int d = 0; d < 3; d++)
                w += N[d] * (G[d][0] * u[0] + G[d][1] * u[1] + G[d][2] * u[2]);
            eq->dw[i] += w;
        }
    }
}

static int equilibrium_build(const tt_model *m, const tt_modes *md, int nm, const tt_aero_opts *o,
                             int csir, equilibrium *eq, tt_err *err)
{
    memset(eq, 0, sizeof *eq);
    int rc;
    if ((rc = equilibrium_open(m, md, nm, o, csir, eq, err)) || (rc = steady_flow(m, o, eq, err)))
        goto fail;
    chordwise_segments(eq);
    if ((rc = segment_motion(m, md, o, eq, err))) goto fail;
    if (!csir) return TT_OK;
    if ((rc = unit_velocities(o, eq, err)) || (rc = moving_horseshoes(m, md, o, eq, err))) goto fail;
    enhanced_bc(o, eq);
    return TT_OK;
fail:
    equilibrium_free(eq);
    return rc;
}

/* ---- complex 3-vectors --------------------------------------------------------- */

static void ccross(const double complex a[3], const double b[3], double complex r[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* Kutta-Joukowski change on a segment l at a point with steady flow
 * (vi + v0)/U (vi the free stream in the surface's axes, v0 induced),
 * moving with (u, theta), per unit q, dv the change of the induced velocity
 * there; the part 2 dgam (x x l) is the DLM's pressure load:
 *   2 dgam ((vi - x + v0) x l) + 2 gam0 [ (-i kd u + dv) x l + (vi + v0) x (theta x l) ]. */
static void kj_seg(double complex dgam, double gam0, const double vi[3], const double v0[3],
                   const double l[3], const double u[3], const double th[3],
                   const double complex dv[3], double kd, double complex f[3])
{
    double vl[3], tl[3], V0[3], V1[3], rot[3];
    for (int d = 0; d < 3; d++) { V0[d] = vi[d] + v0[d]; V1[d] = V0[d] - (d == 0); }
    tt_v3_cross(V1, l, vl);
    tt_v3_cross(th, l, tl);
    tt_v3_cross(V0, tl, rot);
    double complex vel[3], ul[3];
    for (int d = 0; d < 3; d++) vel[d] = -I * kd * u[d] + dv[d];
    ccross(vel, l, ul);
    for (int d = 0; d < 3; d++) f[d] = 2 * dgam * vl[d] + 2 * gam0 * (ul[d] + rot[d]);
}

/* dv = (change of v0 moving with the mode) + sum_s unit[s] dgam_s, unit[s]
 * the velocity of unit-circulation horseshoe s at the point. */
static void dv_at(const double *unit, int n, const double complex *dgam, const double dmove[3],
                  double complex dv[3])
{
    for (int d = 0; d < 3; d++) dv[d] = dmove[d];
    for (int s = 0; s < n; s++) {
        if (dgam[s] == 0) continue;
        for (int d = 0; d < 3; d++) dv[d] += unit[(size_t)s * 3 + d] * dgam[s];
    }
}

/* Q[j][i] += phi_j(point) . f (f the force of mode i). */
static void gen_add(tt_cmat *Q, int i, const double (*u)[3], size_t stride, size_t idx,
                    const double complex f[3], int chordwise)
{
    for (int j = 0; j < Q->rows; j++) {
        const double *phi = u[(size_t)j * stride + idx];
        double complex s = (chordwise ? phi[0] * f[0] : 0) + phi[1] * f[1] + phi[2] * f[2];
        TT_AT(Q, j, i) += s;
    }
}

static int add_quadratic(const tt_model *m, const tt_modes *md, const equilibrium *eq, int chordwise,
                         tt_cmat *Q, tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    for (int p = 0; p < eq->nbox; p++) {
        if (eq->g0[p] == 0) continue;
        tt_attach at = tt_aero_surface(m->aero, b->surf[p])->attach;
        if (at.kind == TT_ATTACH_NONE) continue;
        for (int i = 0; i < eq->nmodes; i++)
            for (int j = i; j < eq->nmodes; j++) {
                double psi[3];
                if (tt_modes_quadratic(m->st, md, i, j, at, b->load[p], psi, err)) return err->code;
                double v = (chordwise ? eq->F0[p][0] * psi[0] : 0) + eq->F0[p][1] * psi[1] +
                           eq->F0[p][2] * psi[2];
                TT_AT(Q, i, j) += v;
                if (j != i) TT_AT(Q, j, i) += v;
            }
    }
    return TT_OK;
}

/* The AiM terms (1)-(3) at kd = k/bref. */
static void add_aim(const equilibrium *eq, double kd, double cv, int chordwise, tt_cmat *Q)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox;
    size_t ns = (size_t)eq->nseg;
    for (int i = 0; i < eq->nmodes; i++) {
        for (int p = 0; p < n; p++) {
            const double *F0 = eq->F0[p];
            if (eq->g0[p] == 0) continue;
            size_t ix = (size_t)i * n + p;
            const double *u = eq->bm->ul[ix], *t = eq->bm->tl[ix];
            double tilt[3];
            tt_v3_cross(t, F0, tilt);
            double complex f[3];
            for (int d = 0; d < 3; d++) f[d] = tilt[d] + F0[d] * cv * (-I * kd * u[0]);
            gen_add(Q, i, eq->bm->ul, (size_t)n, (size_t)p, f, chordwise);
        }
        for (int g = 0; g < eq->nseg; g++) {
            if (eq->seg_g0[g] == 0) continue;
            size_t ix = (size_t)i * ns + g;
            const double *N = b->normal[g / 2], *l = eq->seg_l[g], *u = eq->seg_u[ix], *t = eq->seg_theta[ix];
            /* sideslip: the change of the relative flow in the surface's axes,
             * -i kd u - theta x V, across the segment (unit s = N x l / |l|) */
            double sv[3], ll = sqrt(tt_v3_dot(l, l)), tx[3], sl[3];
            tt_v3_cross(N, l, sv);
            for (int d = 0; d < 3; d++) sv[d] /= ll;
            tt_v3_cross(t, eq->free_stream[g / 2], tx);
            double complex beta = 0;
            for (int d = 0; d < 3; d++) beta += (-I * kd * u[d] - tx[d]) * sv[d];
            tt_v3_cross(sv, l, sl);
            double complex fn = 2 * eq->seg_g0[g] * beta * tt_v3_dot(sl, N), f[3];
            for (int d = 0; d < 3; d++) f[d] = fn * N[d];
            gen_add(Q, i, eq->seg_u, ns, (size_t)g, f, chordwise);
        }
    }
}

/* The CSIR terms at kd given the Qjj of that k. */
static int add_csir(const equilibrium *eq, const tt_cmat *Qjj, double kd, int chordwise, tt_cmat *Q,
                    tt_err *err)
{
    const tt_boxes *b = eq->boxes;
    int n = eq->nbox, nm = eq->nmodes;
    size_t ns = (size_t)eq->nseg;
    tt_mat *W1 = tt_mat_alloc(n, nm), *W2 = tt_mat_alloc(n, nm);
    tt_cmat *W = tt_cmat_alloc(n, nm), *dW = tt_cmat_alloc(n, nm);
    tt_cmat *P = tt_cmat_alloc(n, nm), *dP = tt_cmat_alloc(n, nm);
    double complex *dg = malloc((ns + (size_t)n) * sizeof *dg), *db = dg + ns;
    if (!W1 || !W2 || !W || !dW || !P || !dP || !dg) {
        tt_mat_free(W1); tt_mat_free(W2); tt_cmat_free(W); tt_cmat_free(dW);
        tt_cmat_free(P); tt_cmat_free(dP); free(dg);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    tt_aero_normalwash(b, eq->bm, W1, W2);
    for (int h = 0; h < nm; h++)
        for (int p = 0; p < n; p++) {
            /* the surface inclined on the structure by its incidence: the
             * motion's normal component -u'.(N_inc - n) (fore-aft motion
             * through the inclined surface, the circulation part) */
            double wx = -tt_v3_dot(eq->dN[p], eq->bm->uj[(size_t)h * n + p]);
            TT_AT(W, p, h) = TT_AT(W1, p, h) + I * kd * (TT_AT(W2, p, h) + wx) + eq->dw[(size_t)h * n + p];
            TT_AT(dW, p, h) = I * kd * wx + eq->dw[(size_t)h * n + p];
        }
    tt_linalg_zgemm('N', 'N', 1, Qjj, W, 0, P);     /* dcp of the enhanced condition */
    tt_linalg_zgemm('N', 'N', 1, Qjj, dW, 0, dP);   /* its part beyond the DLM */
    for (int i = 0; i < nm; i++) {
        /* circulation changes: per horseshoe, summed along the strips */
        for (int p = 0; p < n; p++) {
            db[p] = TT_AT(P, p, i) * b->dx[p] / 2;
            dg[2 * p] = db[p] + (b->row[p] > 0 ? dg[2 * (p - 1)] : 0);
            dg[2 * p + 1] = dg[2 * p];
        }
        for (int p = 0; p < n; p++) {
            size_t ix = (size_t)i * n + p;
            /* pressure load of the added dcp */
            double complex f[3], g[3], dv[3];
            for (int d = 0; d < 3; d++) f[d] = TT_AT(dP, p, i) * b->area[p] * b->normal[p][d];
            /* chordwise = 0 keeps the DLM-type pressure load whole */
            gen_add(Q, i, eq->bm->ul, (size_t)n, (size_t)p, f, 1);
            if (eq->g0[p] == 0 && db[p] == 0) continue;
            double lb[3];
            tt_v3_sub(b->P3[p], b->P1[p], lb);
            dv_at(eq->unit_load + (size_t)p * n * 3, n, db, eq->dv0_load[ix], dv);
            kj_seg(db[p], eq->g0[p], eq->free_stream[p], eq->v0_load[p], lb, eq->bm->ul[ix], eq->bm->tl[ix], dv, kd, g);
            gen_add(Q, i, eq->bm->ul, (size_t)n, (size_t)p, g, chordwise);
        }
        for (int gi = 0; gi < eq->nseg; gi++) {
            if (eq->seg_g0[gi] == 0 && dg[gi] == 0) continue;
            size_t ix = (size_t)i * ns + gi;
            double complex f[3], dv[3];
            dv_at(eq->unit_seg + (size_t)gi * n * 3, n, db, eq->dv0_seg[ix], dv);
            kj_seg(dg[gi], eq->seg_g0[gi], eq->free_stream[gi / 2], eq->v0_seg[gi], eq->seg_l[gi], eq->seg_u[ix], eq->seg_theta[ix], dv, kd, f);
            gen_add(Q, i, eq->seg_u, ns, (size_t)gi, f, chordwise);
        }
    }
    tt_mat_free(W1); tt_mat_free(W2); tt_cmat_free(W); tt_cmat_free(dW);
    tt_cmat_free(P); tt_cmat_free(dP); free(dg);
    return TT_OK;
}

int tt_tterms_gaf(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                  const double *k, int nk, const tt_aero_opts *o, const tt_tterms_opts *t,
                  tt_cmat **Q, tt_err *err)
{
    for (int i = 0; i < nk; i++) Q[i] = NULL;
    if (t->method != TT_TTERMS_AIM && t->method != TT_TTERMS_CSIR)
        return TT_ERR(err, TT_EINVAL, "unknown T-tail terms method %d", t->method);
    if (nmodes < 1 || nmodes > md->n)
        return TT_ERR(err, TT_EINVAL, "nmodes must be in 1..%d (got %d)", md->n, nmodes);
    if (o->ysym) return TT_ERR(err, TT_EINVAL, "half models (sym) are not supported");
    if (!(o->mach >= 0 && o->mach < 1))
        return TT_ERR(err, TT_EINVAL, "mach must be in [0, 1): subsonic only (got %g)", o->mach);
    for (int i = 0; i < nk; i++)
        if (!(k[i] >= 0)) return TT_ERR(err, TT_EINVAL, "k must be >= 0 (got %g)", k[i]);
    equilibrium eq;
    if (equilibrium_build(m, md, nmodes, o, t->method == TT_TTERMS_CSIR, &eq, err)) return err->code;
    tt_cmat *Qq = tt_cmat_alloc(nmodes, nmodes);
    if (!Qq) { equilibrium_free(&eq); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    if (t->quadratic && add_quadratic(m, md, &eq, t->chordwise, Qq, err)) goto fail;
    for (int i = 0; i < nk; i++) {
        if (tt_interrupt_pending()) { TT_ERR(err, TT_EINTR, "interrupted"); goto fail; }
        double kd = k[i] / m->bref;
        tt_cmat *Qjj;
        if (tt_dlm_qjj(eq.boxes, kd, o, &Qjj, err)) goto fail;
        int rc = tt_aero_gaf_from_qjj(eq.boxes, eq.bm, Qjj, kd, &Q[i], err);
        if (!rc) {
            if (t->method == TT_TTERMS_AIM) add_aim(&eq, kd, t->cv, t->chordwise, Q[i]);
            else rc = add_csir(&eq, Qjj, kd, t->chordwise, Q[i], err);
        }
        tt_cmat_free(Qjj);
        if (rc) goto fail;
        if (t->quadratic)
            for (size_t e = 0; e < (size_t)nmodes * nmodes; e++) Q[i]->a[e] += Qq->a[e];
    }
    tt_cmat_free(Qq);
    equilibrium_free(&eq);
    return TT_OK;
fail:
    tt_cmat_free(Qq);
    equilibrium_free(&eq);
    for (int i = 0; i < nk; i++) { tt_cmat_free(Q[i]); Q[i] = NULL; }
    return err->code;
}

/* ---- steady consistency check ------------------------------------------------- */

int tt_tterms_steady_gforce(const struct tt_model *m, const struct tt_modes *md, int nmodes,
                            const tt_aero_opts *o, int mode, double eps, double *G, tt_err *err)
{
    if (nmodes < 1 || nmodes > md->n || mode < 0 || mode >= md->n)
        return TT_ERR(err, TT_EINVAL, "mode %d / nmodes %d out of range 1..%d",
                      mode + 1, nmodes, md->n);
    if (tt_aero_resolve(m->aero, m->st, err)) return err->code;
    tt_boxes *b0 = NULL, *b = NULL;
    tt_boxmodes *bm = NULL;
    int rc;
    if ((rc = tt_aero_boxes(m->aero, o, &b0, err)) || (rc = tt_aero_boxes(m->aero, o, &b, err)) ||
        (rc = tt_aero_spline(m->aero, m->st, b0, md, nmodes, &bm, err)))
        goto done;
    for (int p = 0; p < b->n; p++) {
        tt_attach at = tt_aero_surface(m->aero, b->surf[p])->attach;
        if (at.kind == TT_ATTACH_NONE) continue;
        for (int q = 0; q < 4; q++) {
            double u[3], th[3];
            if ((rc = tt_modes_point(m->st, md, mode, at, b0->corner[p][q], u, th, err))) goto done;
            for (int d = 0; d < 3; d++) b->corner[p][q][d] += eps * u[d];
        }
    }
    if ((rc = tt_boxes_finish(b, err))) goto done;
    int n = b->n;
    tt_mat *D = tt_mat_alloc(n, n), *w = tt_mat_alloc(n, 1);
    if (!D || !w) {
        tt_mat_free(D); tt_mat_free(w);
        rc = TT_ERR(err, TT_ENOMEM, "out of memory");
        goto done;
    }
    for (int p = 0; p < n; p++) w->a[p] = -b->normal[p][0];
    if (!(rc = tt_vlm_d0(b, o, D, err)) && !(rc = tt_linalg_solve(D, w, err))) {
        for (int j = 0; j < nmodes; j++) {
            G[j] = 0;
            for (int p = 0; p < n; p++)
                G[j] += w->a[p] * b->area[p] * tt_v3_dot(b->normal[p], bm->ul[(size_t)j * n + p]);
        }
    }
    tt_mat_free(D);
    tt_mat_free(w);
done:
    tt_boxes_free(b0);
    tt_boxes_free(b);
    tt_boxmodes_free(bm);
    return rc;
}
