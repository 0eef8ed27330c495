/* Surface definition checks and box geometry (ttail-methods(7) 3.1), with the
 * incidence and angle-of-attack rotations applied. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"

#define DEG (M_PI / 180.0)

/* Span and chord fractions must start at 0 and end at 1 to this: the
 * rounding of fractions a user or a deck computed. */
static const double TT_SURF_FRAC_TOL = 1e-12;
/* PanelAero's alignment rule applies to surfaces whose normals are within
 * this angle [deg] and whose planes are within TT_SURF_COPLANAR_GAP of the
 * longer chord: where a misaligned box edge makes the AIC inaccurate. */
static const double TT_SURF_COPLANAR_DEG = 5;
static const double TT_SURF_COPLANAR_GAP = 0.05;
/* Box edges of two such surfaces line up when within this fraction of the
 * narrower strip: far below any intended strip width. */
static const double TT_SURF_EDGE_TOL = 1e-3;
/* A positive floor under a length scale, so that a zero chord gives a
 * tolerance and not 0 (the smallest normal double is 2e-308). */
static const double TT_SURF_SCALE_MIN = 1e-300;
/* A box whose area is below this fraction of the chord squared has zero
 * area (rounding of a zero chord or span): its AIC row would be singular. */
static const double TT_SURF_ZERO_AREA = 1e-12;
/* A surface lies in a plane (y = 0, z = 0), or a hinge is normal to x,
 * when its offset is below this fraction of its chord (or the axis' length). */
static const double TT_SURF_IN_PLANE = 1e-9;

static double *fracs_copy(const double *f, int n)
{
    double *r = malloc((size_t)(n + 1) * sizeof *r);
    if (!r) return NULL;
    for (int i = 0; i <= n; i++) r[i] = f ? f[i] : (double)i / n;
    return r;
}

static int fracs_check(const double *f, int n, const char *sname, const char *what, tt_err *err)
{
    if (fabs(f[0]) > TT_SURF_FRAC_TOL || fabs(f[n] - 1) > TT_SURF_FRAC_TOL)
        return TT_ERR(err, TT_EINVAL, "surface '%s': %s must run from 0 to 1", sname, what);
    for (int i = 0; i < n; i++)
        if (!(f[i + 1] > f[i]))
            return TT_ERR(err, TT_EINVAL, "surface '%s': %s must increase strictly", sname, what);
    return TT_OK;
}

/* Corner c of box (strip i, row r) of surface s, undeformed. */
static void corner(const tt_surface *s, int i, int r, int c, double p[3])
{
    double eta = s->span_frac[(c == 0 || c == 1) ? i : i + 1];
    double xi = s->chord_frac[(c == 0 || c == 3) ? r : r + 1];
    double ch = s->chord[0] + eta * (s->chord[1] - s->chord[0]);
    for (int d = 0; d < 3; d++) p[d] = s->le[0][d] + eta * (s->le[1][d] - s->le[0][d]);
    p[0] += xi * ch;
}

static void unit(double v[3])
{
    double n = sqrt(tt_v3_dot(v, v));
    if (n > 0) for (int d = 0; d < 3; d++) v[d] /= n;
}

/* Spanwise coordinate of the strip edges of s, measured along t from o. */
static void strip_edges(const tt_surface *s, const double o[3], const double t[3], double *e)
{
    for (int i = 0; i <= s->nspan; i++) {
        double p[3], d[3];
        for (int k = 0; k < 3; k++)
            p[k] = s->le[0][k] + s->span_frac[i] * (s->le[1][k] - s->le[0][k]);
        tt_v3_sub(p, o, d);
        e[i] = tt_v3_dot(d, t);
    }
}

static int has_edge(const double *e, int n, double v, double tol)
{
    for (int i = 0; i <= n; i++)
        if (fabs(e[i] - v) <= tol) return 1;
    return 0;
}

/* PanelAero's rule: streamwise box edges of surfaces in (nearly) the same
 * plane must line up, or the AIC is wrong (near-planar) or singular (planar). */
static void check_alignment(const tt_aero *a, const tt_surface *s)
{
    double xs[3] = { 1, 0, 0 }, sp[3], n[3];
    tt_v3_sub(s->le[1], s->le[0], sp);
    tt_v3_cross(xs, sp, n);
    unit(n);
    double cmax = fmax(s->chord[0], s->chord[1]);
    for (int j = 0; j < a->n; j++) {
        const tt_surface *o = &a->s[j];
        double sp2[3], n2[3], d[3];
        tt_v3_sub(o->le[1], o->le[0], sp2);
        tt_v3_cross(xs, sp2, n2);
        unit(n2);
        if (fabs(tt_v3_dot(n, n2)) < cos(TT_SURF_COPLANAR_DEG * DEG)) continue;
        double tol = TT_SURF_COPLANAR_GAP * fmax(cmax, fmax(o->chord[0], o->chord[1]));
        int near = 1;
        for (int k = 0; k < 2; k++) {
            tt_v3_sub(s->le[k], o->le[0], d);
            if (fabs(tt_v3_dot(d, n2)) > tol) near = 0;
        }
        if (!near) continue;
        double t[3];   /* spanwise direction in the common plane, normal to x */
        tt_v3_cross(n2, xs, t);
        unit(t);
        double *e1 = malloc(sizeof(double) * (size_t)(s->nspan + o->nspan + 2));
        if (!e1) return;
        double *e2 = e1 + s->nspan + 1;
        strip_edges(s, o->le[0], t, e1);
        strip_edges(o, o->le[0], t, e2);
        double lo1 = fmin(e1[0], e1[s->nspan]), hi1 = fmax(e1[0], e1[s->nspan]);
        double lo2 = fmin(e2[0], e2[o->nspan]), hi2 = fmax(e2[0], e2[o->nspan]);
        double lo = fmax(lo1, lo2), hi = fmin(hi1, hi2);
        double etol = TT_SURF_EDGE_TOL * fmin((hi1 - lo1) / s->nspan, (hi2 - lo2) / o->nspan);
        int bad = 0;
        if (hi - lo > etol) {
            for (int i = 0; i <= s->nspan; i++)
                if (e1[i] >= lo - etol && e1[i] <= hi + etol && !has_edge(e2, o->nspan, e1[i], etol))
                    bad = 1;
            for (int i = 0; i <= o->nspan; i++)
                if (e2[i] >= lo - etol && e2[i] <= hi + etol && !has_edge(e1, s->nspan, e2[i], etol))
                    bad = 1;
        }
        free(e1);
        if (bad)
            fprintf(stderr, "ttail: warning: surfaces '%s' and '%s' lie in nearly the same plane "
                    "but their strip edges do not line up (the DLM needs aligned streamwise "
                    "box edges)\n", s->name, o->name);
    }
}

int tt_aero_add_surface(tt_aero *a, const tt_surface *in, tt_err *err)
{
    if (!in->name[0]) return TT_ERR(err, TT_EINVAL, "a name is required");
    if (tt_aero_find(a, in->name) >= 0)
        return TT_ERR(err, TT_EINVAL, "surface '%s': a surface of that name exists", in->name);
    if (in->nspan < 1) return TT_ERR(err, TT_EINVAL, "surface '%s': nspan must be >= 1 (got %d)",
                                     in->name, in->nspan);
    if (in->nchord < 1) return TT_ERR(err, TT_EINVAL, "surface '%s': nchord must be >= 1 (got %d)",
                                      in->name, in->nchord);
    if (!(in->chord[0] >= 0 && in->chord[1] >= 0))
        return TT_ERR(err, TT_EINVAL, "surface '%s': chords must not be negative", in->name);
    for (int k = 0; k < 2; k++)
        for (int d = 0; d < 3; d++)
            if (!isfinite(in->le[k][d]) || !isfinite(in->chord[k]))
                return TT_ERR(err, TT_EINVAL, "surface '%s': le and chord must be finite", in->name);
    if (in->span_frac && fracs_check(in->span_frac, in->nspan, in->name, "span_frac", err))
        return err->code;
    if (in->chord_frac && fracs_check(in->chord_frac, in->nchord, in->name, "chord_frac", err))
        return err->code;
    tt_surface s = *in;
    s.span_frac = fracs_copy(in->span_frac, in->nspan);
    s.chord_frac = fracs_copy(in->chord_frac, in->nchord);
    if (!s.span_frac || !s.chord_frac) goto nomem;
    s.attach.kind = TT_ATTACH_NONE;
    s.attach.id = 0;
    /* Zero-area boxes (zero chord at a side, zero span) make the AIC singular. */
    double scale = fmax(fmax(s.chord[0], s.chord[1]), TT_SURF_SCALE_MIN);
    for (int i = 0; i < s.nspan; i++)
        for (int r = 0; r < s.nchord; r++) {
            double c[4][3], l1[3], b1[3], l2[3], b2[3], lm[3], bm[3], x[3];
            for (int k = 0; k < 4; k++) corner(&s, i, r, k, c[k]);
            tt_v3_sub(c[1], c[0], l1); tt_v3_sub(c[2], c[3], l2);
            tt_v3_sub(c[3], c[0], b1); tt_v3_sub(c[2], c[1], b2);
            for (int d = 0; d < 3; d++) { lm[d] = (l1[d] + l2[d]) / 2; bm[d] = (b1[d] + b2[d]) / 2; }
            tt_v3_cross(lm, bm, x);
            double A = sqrt(tt_v3_dot(x, x));
            tt_v3_cross(l1, b1, x);
            if (!(A > TT_SURF_ZERO_AREA * scale * scale) || !(tt_v3_dot(x, x) > 0)) {
                free(s.span_frac); free(s.chord_frac);
                return TT_ERR(err, TT_EINVAL, "surface '%s': box %d (strip %d, row %d) has zero area",
                              s.name, i * s.nchord + r + 1, i + 1, r + 1);
            }
        }
    if (a->n == a->cap) {
        int cap = a->cap ? 2 * a->cap : 8;
        tt_surface *ns = realloc(a->s, (size_t)cap * sizeof *ns);
        if (!ns) goto nomem;
        a->s = ns;
        a->cap = cap;
    }
    check_alignment(a, &s);
    a->s[a->n++] = s;
    return TT_OK;
nomem:
    free(s.span_frac); free(s.chord_frac);
    return TT_ERR(err, TT_ENOMEM, "surface '%s': out of memory", in->name);
}

tt_boxes *tt_boxes_alloc(int n)
{
    tt_boxes *b = calloc(1, sizeof *b);
    if (!b) return NULL;
    b->n = n;
    size_t m = (size_t)(n > 0 ? n : 1);
    b->first = calloc(2, sizeof(int));
    b->surf = calloc(m, sizeof(int));
    b->strip = calloc(m, sizeof(int));
    b->row = calloc(m, sizeof(int));
    b->corner = calloc(m, sizeof *b->corner);
    b->P1 = calloc(m, sizeof *b->P1);
    b->P3 = calloc(m, sizeof *b->P3);
    b->ctrl = calloc(m, sizeof *b->ctrl);
    b->load = calloc(m, sizeof *b->load);
    b->mid = calloc(m, sizeof *b->mid);
    b->normal = calloc(m, sizeof *b->normal);
    b->area = calloc(m, sizeof(double));
    b->dx = calloc(m, sizeof(double));
    if (!b->first || !b->surf || !b->strip || !b->row || !b->corner || !b->P1 || !b->P3 ||
        !b->ctrl || !b->load || !b->mid || !b->normal || !b->area || !b->dx) {
        tt_boxes_free(b);
        return NULL;
    }
    b->first[1] = n;
    return b;
}

void tt_boxes_free(tt_boxes *b)
{
    if (!b) return;
    free(b->first); free(b->surf); free(b->strip); free(b->row); free(b->corner);
    free(b->P1); free(b->P3); free(b->ctrl); free(b->load); free(b->mid);
    free(b->normal); free(b->area); free(b->dx);
    free(b);
}

int tt_boxes_finish(tt_boxes *b, tt_err *err)
{
    for (int j = 0; j < b->n; j++) {
        double (*c)[3] = b->corner[j];
        double l1[3], l2[3], b1[3], b2[3], lm[3], bm[3], x[3];
        tt_v3_sub(c[1], c[0], l1); tt_v3_sub(c[2], c[3], l2);
        tt_v3_sub(c[3], c[0], b1); tt_v3_sub(c[2], c[1], b2);
        for (int d = 0; d < 3; d++) { lm[d] = (l1[d] + l2[d]) / 2; bm[d] = (b1[d] + b2[d]) / 2; }
        tt_v3_cross(lm, bm, x);
        b->area[j] = sqrt(tt_v3_dot(x, x));
        tt_v3_cross(l1, b1, x);
        double nn = sqrt(tt_v3_dot(x, x));
        if (!(b->area[j] > 0) || !(nn > 0))
            return TT_ERR(err, TT_EINVAL, "box %d has zero area", j + 1);
        for (int d = 0; d < 3; d++) {
            b->normal[j][d] = x[d] / nn;
            b->P1[j][d] = c[0][d] + 0.25 * l1[d];
            b->P3[j][d] = c[3][d] + 0.25 * l2[d];
            b->load[j][d] = c[0][d] + 0.25 * lm[d] + 0.5 * b1[d];
            b->ctrl[j][d] = c[0][d] + 0.75 * lm[d] + 0.5 * b1[d];
            b->mid[j][d] = c[0][d] + 0.5 * lm[d] + 0.5 * b1[d];
        }
        b->dx[j] = lm[0];
    }
    return TT_OK;
}

/* A surface that lies in the plane of an image system coincides with its
 * own image: with the floor its load has no meaning (the AIC pairs every
 * box with itself at zero distance), with sym the half model's matrix is
 * singular (symmetric) or counts the surface twice (antisymmetric). A
 * surface that crosses y = 0 overlaps its mirror: its boxes meet their
 * images at near-zero distance, and the matrix is near-singular (a norm
 * of 1e18 where the whole model gives 15) or singular (ttail-methods(7)
 * 3.7). The floor is not checked so: a fin rooted on the floor dips
 * below it by a few percent of its chord at an angle of attack, which
 * the wind-tunnel model allows. */
static int check_images(const tt_aero *a, const tt_aero_opts *o, const tt_boxes *b, tt_err *err)
{
    if (!o || (!o->floor && !o->ysym)) return TT_OK;
    for (int is = 0; is < a->n; is++) {
        const tt_surface *s = &a->s[is];
        double ymax = 0, zmax = 0, ylo = 0, yhi = 0;
        for (int j = b->first[is]; j < b->first[is + 1]; j++)
            for (int c = 0; c < 4; c++) {
                const double *p = b->corner[j][c];
                ymax = fmax(ymax, fabs(p[1]));
                zmax = fmax(zmax, fabs(p[2]));
                ylo = fmin(ylo, p[1]); yhi = fmax(yhi, p[1]);
            }
        double tol = TT_SURF_IN_PLANE * fmax(fmax(s->chord[0], s->chord[1]), TT_SURF_SCALE_MIN);
        if (o->ysym && ylo < -tol && yhi > tol)
            return TT_ERR(err, TT_EINVAL, "surface '%s' crosses the symmetry plane y = 0 (y from %.6g to %.6g) "
                          "and overlaps its mirror image: a half model (sym) takes one side only; "
                          "model that half, or both halves with sym = \"none\"", s->name, ylo, yhi);
        if (o->floor && zmax <= tol)
            return TT_ERR(err, TT_EINVAL, "surface '%s' lies in the floor plane z = 0 and "
                          "coincides with its floor image: raise it above the floor or set floor = false",
                          s->name);
        if (o->ysym && ymax <= tol)
            return TT_ERR(err, TT_EINVAL, "surface '%s' lies in the symmetry plane y = 0 and "
                          "coincides with its mirror image: a half model (sym) cannot carry it; "
                          "model both halves with sym = \"none\"", s->name);
    }
    return TT_OK;
}

/* Rotation matrix by angle t about unit axis u (right hand). */
static void rotmat(const double u[3], double t, double R[3][3])
{
    double c = cos(t), s = sin(t), C = 1 - c;
    R[0][0] = c + u[0] * u[0] * C;        R[0][1] = u[0] * u[1] * C - u[2] * s; R[0][2] = u[0] * u[2] * C + u[1] * s;
    R[1][0] = u[1] * u[0] * C + u[2] * s; R[1][1] = c + u[1] * u[1] * C;        R[1][2] = u[1] * u[2] * C - u[0] * s;
    R[2][0] = u[2] * u[0] * C - u[1] * s; R[2][1] = u[2] * u[1] * C + u[0] * s; R[2][2] = c + u[2] * u[2] * C;
}

static void rotate(double p[3], const double R[3][3], const double o[3])
{
    double d[3], r[3];
    tt_v3_sub(p, o, d);
    for (int i = 0; i < 3; i++) r[i] = R[i][0] * d[0] + R[i][1] * d[1] + R[i][2] * d[2];
    for (int i = 0; i < 3; i++) p[i] = o[i] + r[i];
}

void tt_surface_hinge(const tt_surface *s, double ax[3])
{
    tt_v3_sub(s->le[1], s->le[0], ax);
    /* the hinge of an all-moving surface is normal to the free stream: a
     * swept surface turns about its span's projection on the y-z plane, so
     * the two swept halves of one tailplane turn as one body */
    if (hypot(ax[1], ax[2]) > TT_SURF_IN_PLANE * tt_v3_norm(ax)) ax[0] = 0;
    unit(ax);
}

void tt_surface_incline(const tt_surface *s, double inc, double (*p)[3], int n)
{
    double ax[3], R[3][3];
    tt_surface_hinge(s, ax);
    rotmat(ax, inc * DEG, R);
    for (int i = 0; i < n; i++) rotate(p[i], R, s->pivot);
}

int tt_aero_boxes(const tt_aero *a, const tt_aero_opts *o, tt_boxes **out, tt_err *err)
{
    *out = NULL;
    int n = tt_aero_nboxes(a);
    if (n == 0) return TT_ERR(err, TT_EINVAL, "the model has no lifting surfaces");
    if (o && o->nincidence > a->n)
        return TT_ERR(err, TT_EINVAL, "incidence: %d values for %d surfaces", o->nincidence, a->n);
    tt_boxes *b = tt_boxes_alloc(n);
    if (!b) return TT_ERR(err, TT_ENOMEM, "out of memory");
    free(b->first);
    b->first = malloc((size_t)(a->n + 1) * sizeof(int));
    if (!b->first) { tt_boxes_free(b); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    b->nsurf = a->n;
    double Raoa[3][3], yax[3] = { 0, 1, 0 }, org[3] = { 0, 0, 0 };
    double aoa = o ? o->aoa : 0;
    rotmat(yax, aoa * DEG, Raoa);
    int j = 0;
    for (int is = 0; is < a->n; is++) {
        const tt_surface *s = &a->s[is];
        b->first[is] = j;
        double inc = (o && is < o->nincidence && o->incidence) ? o->incidence[is] : 0;
        if (inc != 0 && !s->has_pivot) {
            tt_boxes_free(b);
            return TT_ERR(err, TT_EINVAL, "incidence: surface '%s' has no pivot", s->name);
        }
        for (int i = 0; i < s->nspan; i++)
            for (int r = 0; r < s->nchord; r++, j++) {
                b->surf[j] = is; b->strip[j] = i; b->row[j] = r;
                for (int c = 0; c < 4; c++) corner(s, i, r, c, b->corner[j][c]);
            }
        double (*pts)[3] = b->corner[b->first[is]];
        int npts = 4 * (j - b->first[is]);
        if (inc != 0) tt_surface_incline(s, inc, pts, npts);
        if (aoa != 0)
            for (int q = 0; q < npts; q++) rotate(pts[q], Raoa, org);
    }
    b->first[a->n] = j;
    if (tt_boxes_finish(b, err) || check_images(a, o, b, err)) { tt_boxes_free(b); return err->code; }
    *out = b;
    return TT_OK;
}
