/* Vortex-ring lattice of the UVLM built from the surface descriptions:
 * box grid, incidence about the pivot, the fin-HTP junction remedy, rings
 * shifted a quarter box aft, wake geometry and the intersection check. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/vec3.h"
#include "uvlm_priv.h"

/* Default vortex core radius (option core), a fraction of the longest
 * chord: only a guard against the kernel's singularity on a segment, far
 * inside any box, so that it changes no result. */
#define TT_UVLM_CORE 1e-6
/* A wake length that is a whole number of rows to this (rounding of
 * wake * cref / dxw) takes that number, not one more. */
static const double TT_UVLM_WHOLE = 1e-9;
/* The lattice's geometric tolerance, a fraction of the longest chord
 * (points that coincide, surfaces that cross): far above rounding, far
 * below a box. A side edge touches another surface's outline within
 * TT_UVLM_TOUCH times it (1e-6 of the chord: surfaces a user joined by
 * hand, with their rounding). */
static const double TT_UVLM_GEOM_TOL = 1e-9;
static const double TT_UVLM_TOUCH = 1e3;

void tt_uvlm_opts_init(tt_uvlm_opts *o)
{
    o->wake = 10.0;
    o->floor = 0;
    o->aoa = 0.0;
    o->chordwise = 1;
    o->quadratic = 0;
    o->order = 2;
    o->convection = TT_UVLM_EXACT;
    o->newmark_damp = 0.0;
    o->core = TT_UVLM_CORE;
    o->junction = TT_UVLM_JFLAT;
    o->junction_core = 0.25;
    o->wake_motion = 1;
    o->te_share = 1;
    o->progress.fn = NULL;
    o->progress.ctx = NULL;
    o->cache = 1;
    o->cache_bytes = 512e6;
}

static double frac(const double *f, int i, int n) { return f ? f[i] : (double)i / n; }

/* Box grid of one surface: G[3*(i*(N+1)+j)], i chordwise, j spanwise. */
static void surface_grid(const tt_surface *s, double *G)
{
    int M = s->nchord, N = s->nspan;
    for (int j = 0; j <= N; j++) {
        double f = frac(s->span_frac, j, N), le[3];
        double c = s->chord[0] + f * (s->chord[1] - s->chord[0]);
        for (int k = 0; k < 3; k++) le[k] = s->le[0][k] + f * (s->le[1][k] - s->le[0][k]);
        for (int i = 0; i <= M; i++) {
            double *g = G + 3 * (i * (N + 1) + j);
            g[0] = le[0] + frac(s->chord_frac, i, M) * c;
            g[1] = le[1];
            g[2] = le[2];
        }
    }
}

/* Is p inside the planar quad q (corners in order, plane normal nrm) with margin tol? */
static int inside_quad(const double q[4][3], const double nrm[3], const double p[3], double tol)
{
    for (int e = 0; e < 4; e++) {
        double a[3], b[3], c[3], len;
        tt_v3_sub(q[(e + 1) % 4], q[e], a);
        tt_v3_sub(p, q[e], b);
        tt_v3_cross(a, b, c);
        len = tt_v3_norm(a);
        if (tt_v3_dot(c, nrm) / len < tol) return 0;
    }
    return 1;
}

static void outline(const double *G, int M, int N, double q[4][3])
{
    memcpy(q[0], G, 3 * sizeof(double));
    memcpy(q[1], G + 3 * (M * (N + 1)), 3 * sizeof(double));
    memcpy(q[2], G + 3 * (M * (N + 1) + N), 3 * sizeof(double));
    memcpy(q[3], G + 3 * N, 3 * sizeof(double));
}

static void quad_normal(const double q[4][3], double n[3])
{
    double d1[3], d2[3];
    tt_v3_sub(q[2], q[0], d1);
    tt_v3_sub(q[3], q[1], d2);
    tt_v3_cross(d1, d2, n);
    double l = tt_v3_norm(n);
    for (int k = 0; k < 3; k++) n[k] /= l;
}

/* Does surface A pass through the interior of flat surface B? A must have
 * grid points strictly on both sides of B's plane, and one of the points
 * where A meets that plane must lie strictly inside B (a junction along
 * B's edge, or A ending on B, is no crossing). */
static int crosses(const double *GA, int MA, int NA, const double *GB, int MB, int NB, double tol)
{
    double q[4][3], n[3], dmin = 0, dmax = 0;
    outline(GB, MB, NB, q);
    quad_normal(q, n);
    int np = (MA + 1) * (NA + 1);
    for (int v = 0; v < np; v++) {
        double d[3];
        tt_v3_sub(GA + 3 * v, q[0], d);
        double s = tt_v3_dot(d, n);
        dmin = fmin(dmin, s);
        dmax = fmax(dmax, s);
    }
    if (!(dmax > tol && dmin < -tol)) return 0;
    for (int i = 0; i <= MA; i++)
        for (int j = 0; j <= NA; j++)
            for (int dir = 0; dir < 3; dir++) {
                int i2 = i + (dir == 1), j2 = j + (dir == 2);
                if (i2 > MA || j2 > NA) continue;
                const double *a = GA + 3 * (i * (NA + 1) + j), *b = GA + 3 * (i2 * (NA + 1) + j2);
                double da[3], db[3], p[3];
                tt_v3_sub(a, q[0], da);
                tt_v3_sub(b, q[0], db);
                double sa = tt_v3_dot(da, n), sb = tt_v3_dot(db, n);
                if (dir == 0) {            /* the grid point itself */
                    if (fabs(sa) > tol) continue;
                    for (int k = 0; k < 3; k++) p[k] = a[k];
                } else {
                    if (!((sa > tol && sb < -tol) || (sa < -tol && sb > tol))) continue;
                    double t = sa / (sa - sb);
                    for (int k = 0; k < 3; k++) p[k] = a[k] + t * (b[k] - a[k]);
                }
                if (inside_quad(q, n, p, tol)) return 1;
            }
    return 0;
}

void tt_uvlm_lattice_free(tt_uvlm_lattice *lat)
{
    if (!lat) return;
    free(lat->s);
    free(lat->zeta);
    free(lat->seg);
    free(lat);
}

int tt_uvlm_nwake(const tt_uvlm_lattice *lat) { return lat->mw * lat->nstrip; }

static int check_opts(int nsurf, const tt_uvlm_opts *o, tt_err *err)
{
    if (nsurf <= 0) return TT_ERR(err, TT_EINVAL, "the model has no surfaces");
    if (!(o->wake >= 2.0))
        return TT_ERR(err, TT_EINVAL, "wake of %g chords is shorter than two chords", o->wake);
    if (o->order != 1 && o->order != 2)
        return TT_ERR(err, TT_EINVAL, "order must be 1 or 2, not %d", o->order);
    return TT_OK;
}

/* The longest chord cref and the shortest box chord dxw of surface S
 * folded into *cref and *dxw. */
static void chord_scales(const tt_surface *S, double *cref, double *dxw)
{
    int M = S->nchord;
    for (int k = 0; k < 2; k++) {
        if (S->chord[k] > *cref) *cref = S->chord[k];
        for (int i = 0; i < M; i++) {
            double d = S->chord[k] * (frac(S->chord_frac, i + 1, M) - frac(S->chord_frac, i, M));
            if (d < *dxw) *dxw = d;
        }
    }
}

/* Wake rows behind the trailing edge: the wake length over the shortest box
 * chord, as a double (a long wake over a fine lattice overflows an int). */
static double wake_rows(const tt_uvlm_opts *o, double cref, double dxw)
{
    return ceil(o->wake * cref / dxw - TT_UVLM_WHOLE);
}

void tt_uvlm_lattice_size(const tt_surface *const *surf, int nsurf, const tt_uvlm_opts *o,
                          double *K, double *Kw, double *nstrip)
{
    double cref = 0, dxw = INFINITY;
    *K = *Kw = *nstrip = 0;
    for (int s = 0; s < nsurf; s++) {
        chord_scales(surf[s], &cref, &dxw);
        *K += (double)surf[s]->nchord * surf[s]->nspan;
        *nstrip += surf[s]->nspan;
    }
    if (dxw > 0 && isfinite(dxw)) *Kw = wake_rows(o, cref, dxw) * *nstrip;
}

/* Vertex, ring and strip numbering of every surface; the longest chord
 * cref and the shortest box chord dxw. */
static int number_surfaces(const tt_surface *const *surf, tt_uvlm_lattice *lat, double *cref,
                           double *dxw, tt_err *err)
{
    *cref = 0;
    *dxw = INFINITY;
    for (int s = 0; s < lat->nsurf; s++) {
        const tt_surface *S = surf[s];
        int M = S->nchord, N = S->nspan;
        if (M < 1 || N < 1) return TT_ERR(err, TT_EINVAL, "surface '%s' has no boxes", S->name);
        chord_scales(S, cref, dxw);
        tt_uvlm_surf *ls = &lat->s[s];
        snprintf(ls->name, sizeof ls->name, "%s", S->name);
        ls->M = M;
        ls->N = N;
        ls->src = s;
        ls->v0 = lat->nv;
        ls->r0 = lat->K;
        ls->t0 = lat->nstrip;
        lat->nv += (M + 1) * (N + 1);
        lat->K += M * N;
        lat->nstrip += N;
        lat->nseg += (M + 1) * N + M * (N + 1);
    }
    if (!(*dxw > 0)) return TT_ERR(err, TT_EINVAL, "a surface has a box of zero chord");
    return TT_OK;
}

/* Which side edges of surface A (bit 0: j = 0, bit 1: j = N) lie on the
 * flat outline q0 of another surface. */
static int edges_on(const tt_surface *SA, const double *GA, const double q0[4][3], double tol)
{
    int M = SA->nchord, N = SA->nspan, bits = 0;
    double n0[3];
    quad_normal(q0, n0);
    for (int side = 0; side < 2; side++) {
        int j = side ? N : 0, touch = 1;
        for (int i = 0; i <= M && touch; i++) {
            const double *g = GA + 3 * (i * (N + 1) + j);
            double d[3];
            tt_v3_sub(g, q0[0], d);
            if (fabs(tt_v3_dot(d, n0)) > TT_UVLM_TOUCH * tol || !inside_quad(q0, n0, g, -TT_UVLM_TOUCH * tol))
                touch = 0;
        }
        if (touch) bits |= 1 << side;
    }
    return bits;
}

/* The paper's remedy for the gap a rotated surface opens at a junction
 * (extend): the side edges of unrotated surface a that lay on surface b
 * before b's rotation are carried along by it, so they meet the rotated
 * surface again vertex for vertex. Each edge follows one surface only. */
static void follow_junction(const tt_surface *SA, double *GA, const tt_surface *SB, double incb,
                            int edges, int *done)
{
    int M = SA->nchord, N = SA->nspan;
    for (int side = 0; side < 2; side++) {
        if (!(edges & (1 << side)) || (*done & (1 << side))) continue;
        *done |= 1 << side;
        int j = side ? N : 0;
        for (int i = 0; i <= M; i++)
            tt_surface_incline(SB, incb, (double (*)[3])(GA + 3 * (i * (N + 1) + j)), 1);
    }
}

/* The largest distance between a vertex of the side edges of surface a
 * that lay on surface b and the same point turned with b: the width of the
 * gap or overlap the exact junction leaves. */
static double junction_gap(const tt_surface *SA, const double *GA, const tt_surface *SB, double incb,
                           int edges)
{
    int M = SA->nchord, N = SA->nspan;
    double gap = 0;
    for (int side = 0; side < 2; side++) {
        if (!(edges & (1 << side))) continue;
        int j = side ? N : 0;
        for (int i = 0; i <= M; i++) {
            double p[1][3], d[3];
            memcpy(p[0], GA + 3 * (i * (N + 1) + j), sizeof p[0]);
            tt_surface_incline(SB, incb, p, 1);
            tt_v3_sub(p[0], GA + 3 * (i * (N + 1) + j), d);
            gap = fmax(gap, tt_v3_norm(d));
        }
    }
    return gap;
}

/* The rotation by which tt_surface_incline turns directions. */
static void incline_matrix(const tt_surface *S, double inc, double R[3][3])
{
    double p[3][3];
    for (int k = 0; k < 3; k++)
        for (int c = 0; c < 3; c++) p[k][c] = S->pivot[c] + (c == k);
    tt_surface_incline(S, inc, p, 3);
    for (int k = 0; k < 3; k++)
        for (int c = 0; c < 3; c++) R[c][k] = p[k][c] - S->pivot[c];
}

/* Incidence of every surface with a pivot as the junction model says.
 * G holds the box grids of all surfaces, surface s from 3 * v0; pair[a *
 * nsurf + b] gets the side edges of a that lay on b at zero incidence. */
static int incline_surfaces(const tt_surface *const *surf, tt_uvlm_lattice *lat,
                            const double *incidence, tt_uvlm_junction junction, double *G,
                            int *pair, double tol, tt_err *err)
{
    int nsurf = lat->nsurf;
    int *rot = calloc((size_t)nsurf, sizeof *rot), *done = calloc((size_t)nsurf, sizeof *done);
    double (*q0)[4][3] = malloc(sizeof *q0 * (size_t)nsurf);   /* unrotated outlines */
    if (!rot || !q0 || !done) {
        free(rot);
        free(done);
        free(q0);
        return TT_ERR(err, TT_ENOMEM, "out of memory");
    }
    for (int s = 0; s < nsurf; s++) outline(G + 3 * lat->s[s].v0, surf[s]->nchord, surf[s]->nspan, q0[s]);
    for (int a = 0; a < nsurf; a++)
        for (int b = 0; b < nsurf; b++)
            pair[a * nsurf + b] = a == b ? 0 : edges_on(surf[a], G + 3 * lat->s[a].v0, q0[b], tol);
    for (int s = 0; s < nsurf; s++) {
        const tt_surface *S = surf[s];
        double th = incidence ? incidence[s] : 0.0;
        if (th == 0.0 || !S->has_pivot) continue;
        if (junction == TT_UVLM_JFLAT) {
            incline_matrix(S, th, lat->s[s].nrot);
            continue;
        }
        double *Gs = G + 3 * lat->s[s].v0;
        tt_surface_incline(S, th, (double (*)[3])Gs, (S->nchord + 1) * (S->nspan + 1));
        rot[s] = 1;
    }
    lat->jgap = 0;
    for (int a = 0; a < nsurf && junction == TT_UVLM_JEXACT; a++)
        for (int b = 0; b < nsurf; b++)
            if (rot[b] && !rot[a] && pair[a * nsurf + b])
                lat->jgap = fmax(lat->jgap, junction_gap(surf[a], G + 3 * lat->s[a].v0, surf[b],
                                                         incidence[b], pair[a * nsurf + b]));
    for (int a = 0; a < nsurf && junction == TT_UVLM_JEXTEND; a++)
        for (int b = 0; b < nsurf && !rot[a]; b++)
            if (rot[b] && pair[a * nsurf + b])
                follow_junction(surf[a], G + 3 * lat->s[a].v0, surf[b], incidence[b],
                                pair[a * nsurf + b], &done[a]);
    free(rot);
    free(done);
    free(q0);
    return TT_OK;
}

/* Surfaces that cross each other, except, with the exact junction, the
 * pairs that touched at zero incidence: they overlap at their junction. */
static int check_crossings(const tt_surface *const *surf, const tt_uvlm_lattice *lat,
                           const double *G, const int *pair, int exact, double tol, tt_err *err)
{
    int ns = lat->nsurf;
    for (int a = 0; a < ns; a++)
        for (int b = 0; b < ns; b++)
            if (a != b && !(exact && (pair[a * ns + b] || pair[b * ns + a])) && crosses(G + 3 * lat->s[a].v0, surf[a]->nchord, surf[a]->nspan,
                                  G + 3 * lat->s[b].v0, surf[b]->nchord, surf[b]->nspan, tol))
                return TT_ERR(err, TT_EINVAL, "surfaces '%s' and '%s' intersect", surf[a]->name,
                              surf[b]->name);
    return TT_OK;
}

/* Ring vertices a quarter box aft of the grid (the last row a quarter box
 * behind the trailing edge), and each surface's chordwise direction. */
static void place_rings(tt_uvlm_lattice *lat, const double *G)
{
    for (int s = 0; s < lat->nsurf; s++) {
        tt_uvlm_surf *ls = &lat->s[s];
        int M = ls->M, N = ls->N;
        const double *Gs = G + 3 * ls->v0;
        for (int i = 0; i <= M; i++)
            for (int j = 0; j <= N; j++) {
                const double *g = Gs + 3 * (i * (N + 1) + j);
                const double *h = (i < M) ? g + 3 * (N + 1) : g - 3 * (N + 1);
                double w = (i < M) ? 0.25 : -0.25;
                double *z = lat->zeta + 3 * (ls->v0 + i * (N + 1) + j);
                for (int k = 0; k < 3; k++) z[k] = g[k] + w * (h[k] - g[k]);
            }
        double d[3];
        tt_v3_sub(Gs + 3 * (M * (N + 1)), Gs, d);
        double l = tt_v3_norm(d);
        for (int k = 0; k < 3; k++) ls->cdir[k] = d[k] / l;
    }
}

static void add_seg(tt_uvlm_seg *g, int va, int vb, int surf, double share)
{
    g->surf = surf;
    g->share = share;
    g->va = va;
    g->vb = vb;
    g->nring = 0;
}

static void add_ring(tt_uvlm_seg *g, int ring, double sign)
{
    g->ring[g->nring] = ring;
    g->sign[g->nring++] = sign;
}

/* The segments in the order of tt_uvlm_lattice's comment. */
static void number_segments(tt_uvlm_lattice *lat)
{
    tt_uvlm_seg *g = lat->seg;
    double te = lat->te_share ? TT_UVLM_TE_SHARE : 1.0, last = lat->te_share ? TT_UVLM_LAST_SHARE : 1.0;
    for (int s = 0; s < lat->nsurf; s++) {
        const tt_uvlm_surf *ls = &lat->s[s];
        int M = ls->M, N = ls->N, N1 = N + 1;
        for (int i = 0; i <= M; i++)
            for (int j = 0; j < N; j++, g++) {
                add_seg(g, ls->v0 + i * N1 + j, ls->v0 + i * N1 + j + 1, s, i < M ? 1.0 : te);
                add_ring(g, i < M ? ls->r0 + i * N + j : -1 - (ls->t0 + j), 1);
                if (i > 0) add_ring(g, ls->r0 + (i - 1) * N + j, -1);
            }
        for (int i = 0; i < M; i++)
            for (int j = 0; j <= N; j++, g++) {
                add_seg(g, ls->v0 + i * N1 + j, ls->v0 + (i + 1) * N1 + j, s, i < M - 1 ? 1.0 : last);
                if (j > 0) add_ring(g, ls->r0 + i * N + j - 1, 1);
                if (j < N) add_ring(g, ls->r0 + i * N + j, -1);
            }
    }
}

/* Zero-incidence normal, planform area and pivot flag of each surface;
 * its onset normals not turned. */
static void surface_frames(const tt_surface *const *surf, tt_uvlm_lattice *lat)
{
    for (int s = 0; s < lat->nsurf; s++) {
        const tt_surface *S = surf[s];
        tt_uvlm_surf *ls = &lat->s[s];
        double span[3], x[3] = {1, 0, 0};
        tt_v3_sub(S->le[1], S->le[0], span);
        span[0] = 0;
        tt_v3_cross(x, span, ls->n0);
        double l = tt_v3_norm(ls->n0);
        for (int k = 0; k < 3; k++) ls->n0[k] = l > 0 ? ls->n0[k] / l : 0;
        ls->area = 0.5 * (S->chord[0] + S->chord[1]) * tt_v3_norm(span);
        ls->pivot = S->has_pivot;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) ls->nrot[a][b] = a == b;
    }
}

int tt_uvlm_lattice_build(const tt_surface *const *surf, int nsurf, const double *incidence,
                          const tt_uvlm_opts *o, tt_uvlm_lattice **out, tt_err *err)
{
    *out = NULL;
    int rc;
    if ((rc = check_opts(nsurf, o, err))) return rc;
    tt_uvlm_lattice *lat = calloc(1, sizeof *lat);
    double *G = NULL, cref, dxw;
    int *pair = NULL;
    if (!lat || !(lat->s = calloc((size_t)nsurf, sizeof *lat->s))) goto nomem;
    lat->nsurf = nsurf;
    lat->floor = o->floor;
    lat->te_share = o->te_share;
    if ((rc = number_surfaces(surf, lat, &cref, &dxw, err))) goto fail;
    G = malloc(sizeof(double) * 3 * (size_t)lat->nv);
    pair = malloc(sizeof(int) * (size_t)nsurf * nsurf);
    lat->zeta = malloc(sizeof(double) * 3 * (size_t)lat->nv);
    lat->seg = malloc(sizeof *lat->seg * (size_t)lat->nseg);
    if (!G || !pair || !lat->zeta || !lat->seg) goto nomem;
    surface_frames(surf, lat);
    for (int s = 0; s < nsurf; s++) surface_grid(surf[s], G + 3 * lat->s[s].v0);
    double tol = TT_UVLM_GEOM_TOL * cref;
    if ((rc = incline_surfaces(surf, lat, incidence, o->junction, G, pair, tol, err)) ||
        (rc = check_crossings(surf, lat, G, pair, o->junction == TT_UVLM_JEXACT, tol, err)))
        goto fail;
    place_rings(lat, G);
    number_segments(lat);
    double al = o->aoa * M_PI / 180.0;
    lat->uinf[0] = cos(al);
    lat->uinf[1] = 0;
    lat->uinf[2] = sin(al);
    memcpy(lat->wdir, lat->uinf, sizeof lat->wdir);
    if (o->junction == TT_UVLM_JFLAT) {
        lat->wdir[0] = 1;
        lat->wdir[2] = 0;
    }
    lat->cref = cref;
    lat->dxw = dxw;
    double mw = wake_rows(o, cref, dxw);
    /* the wake's rings and their segments are counted in ints */
    if (!(mw * lat->nstrip * 4.0 <= INT_MAX)) {
        rc = TT_ERR(err, TT_EINVAL, "a wake of %g chords needs %g wake rings, too many", o->wake,
                    mw * lat->nstrip);
        goto fail;
    }
    lat->mw = (int)mw;
    lat->core = o->core * cref;
    lat->jcore = o->junction_core * lat->jgap;
    free(G);
    free(pair);
    *out = lat;
    return TT_OK;
nomem:
    rc = TT_ERR(err, TT_ENOMEM, "out of memory");
fail:
    free(G);
    free(pair);
    tt_uvlm_lattice_free(lat);
    return rc;
}

int tt_uvlm_ring_surf(const tt_uvlm_lattice *lat, int r)
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].r0 <= r) s++;
    return s;
}

int tt_uvlm_strip_surf(const tt_uvlm_lattice *lat, int t)
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].t0 <= t) s++;
    return s;
}

void tt_uvlm_onset_normal(const tt_uvlm_lattice *lat, int s, const double n[3], double nb[3])
{
    const double (*R)[3] = lat->s[s].nrot;
    for (int a = 0; a < 3; a++) nb[a] = R[a][0] * n[0] + R[a][1] * n[1] + R[a][2] * n[2];
}

double tt_uvlm_pair_core(const tt_uvlm_lattice *lat, int src, int dst)
{
    return (lat->jcore > 0 && dst >= 0 && src != dst) ? -lat->jcore : lat->core;
}

void tt_uvlm_ring_corners(const tt_uvlm_lattice *lat, int r, int c[4])
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].r0 <= r) s++;
    const tt_uvlm_surf *ls = &lat->s[s];
    int i = (r - ls->r0) / ls->N, j = (r - ls->r0) % ls->N, N1 = ls->N + 1;
    c[0] = ls->v0 + i * N1 + j;
    c[1] = c[0] + 1;
    c[2] = c[0] + N1 + 1;
    c[3] = c[0] + N1;
}

void tt_uvlm_wake_ring(const tt_uvlm_lattice *lat, const double *zeta, int m, int t, double q[4][3])
{
    int s = 0;
    while (s + 1 < lat->nsurf && lat->s[s + 1].t0 <= t) s++;
    const tt_uvlm_surf *ls = &lat->s[s];
    int j = t - ls->t0, base = ls->v0 + ls->M * (ls->N + 1);
    /* Row 0 is attached to the (moving) trailing edge; the rest of the wake
     * is frozen on the steady trailing edge. */
    const double *te0 = lat->zeta + 3 * (base + j), *te1 = lat->zeta + 3 * (base + j + 1);
    for (int k = 0; k < 3; k++) {
        double d0 = m * lat->dxw * lat->wdir[k], d1 = (m + 1) * lat->dxw * lat->wdir[k];
        q[0][k] = (m == 0 ? zeta[3 * (base + j) + k] : te0[k] + d0);
        q[1][k] = (m == 0 ? zeta[3 * (base + j + 1) + k] : te1[k] + d0);
        q[2][k] = te1[k] + d1;
        q[3][k] = te0[k] + d1;
    }
}

void tt_uvlm_ring_geom(const tt_uvlm_lattice *lat, const double *zeta, int r, double c[3],
                       double n[3], double *area)
{
    int v[4];
    tt_uvlm_ring_corners(lat, r, v);
    const double *a = zeta + 3 * v[0], *b = zeta + 3 * v[1], *cc = zeta + 3 * v[2], *d = zeta + 3 * v[3];
    double d1[3], d2[3], x[3];
    for (int k = 0; k < 3; k++) c[k] = 0.25 * (a[k] + b[k] + cc[k] + d[k]);
    tt_v3_sub(cc, a, d1);
    tt_v3_sub(d, b, d2);
    /* corners run (i,j) (i,j+1) (i+1,j+1) (i+1,j): d1 x d2 points along +normal */
    tt_v3_cross(d2, d1, x);
    double l = tt_v3_norm(x);
    for (int k = 0; k < 3; k++) n[k] = x[k] / l;
    if (area) *area = 0.5 * l;
}

double tt_uvlm_seg_gamma(const tt_uvlm_lattice *lat, const tt_uvlm_seg *g, const double *gamma)
{
    double v = 0;
    for (int q = 0; q < g->nring; q++)
        v += g->sign[q] * gamma[g->ring[q] >= 0 ? g->ring[q] : tt_uvlm_te_ring(lat, -1 - g->ring[q])];
    return v;
}

double tt_uvlm_ring_share(const tt_uvlm_lattice *lat, int r)
{
    const tt_uvlm_surf *ls = &lat->s[tt_uvlm_ring_surf(lat, r)];
    return lat->te_share && (r - ls->r0) / ls->N == ls->M - 1 ? TT_UVLM_LAST_SHARE : 1.0;
}

void tt_uvlm_seg_geom(const tt_uvlm_seg *g, const double *zeta, double mid[3], double l[3])
{
    const double *a = zeta + 3 * g->va, *b = zeta + 3 * g->vb;
    for (int k = 0; k < 3; k++) {
        mid[k] = 0.5 * (a[k] + b[k]);
        l[k] = b[k] - a[k];
    }
}
