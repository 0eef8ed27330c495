/* Coupling of the UVLM to a ttail model: lattice from the model's
 * surfaces, the structure's mass-normalised modes evaluated at every
 * lattice vertex (rigid arms from the beam or node the surface follows),
 * their quadratic components for the follower-force stiffness, and the
 * linear model built from them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "model/model.h"
#include "uvlm_priv.h"
#include "uvlm_model.h"

/* ---- the per-model cache of geometric parts ---- */

#define CACHE_MAX 4

typedef struct cache_key {
    unsigned long revision, aero_revision;
    int nmodes, floor, junction, chordwise, psi, ninc, te_share;
    double wake, core, junction_core, aoa;
    double *inc;            /* ninc incidences (not for the flat junction) */
} cache_key;

typedef struct cache_entry {
    cache_key key;
    tt_modes *modes;
    tt_uvlm_modal *md;
    tt_uvlm_geo *geo;
    double bytes;
} cache_entry;

typedef struct uvlm_cache {
    int n;
    cache_entry e[CACHE_MAX];
    unsigned long geo_reused;   /* geometric parts taken over by a new structure */
} uvlm_cache;

static void entry_free(cache_entry *e)
{
    free(e->key.inc);
    tt_modes_free(e->modes);
    tt_uvlm_modal_free(e->md);
    tt_uvlm_geo_free(e->geo);
}

static void cache_free(void *p)
{
    uvlm_cache *c = p;
    if (!c) return;
    for (int i = 0; i < c->n; i++) entry_free(&c->e[i]);
    free(c);
}

static void cache_drop(uvlm_cache *c, int i)
{
    entry_free(&c->e[i]);
    memmove(c->e + i, c->e + i + 1, sizeof *c->e * (size_t)(c->n - i - 1));
    c->n--;
}

/* The key of a call: the incidences always (the flat junction turns the
 * normals of Bv and Fd by them, the others move the lattice), the aoa only
 * when it moves the lattice. */
static int key_fill(cache_key *k, const tt_model *m, int nmodes, int ns, const double *inc,
                    const tt_uvlm_opts *o, int psi)
{
    memset(k, 0, sizeof *k);
    k->revision = m->revision;
    k->aero_revision = m->aero_revision;
    k->nmodes = nmodes;
    k->floor = o->floor;
    k->junction = o->junction;
    k->chordwise = o->chordwise;
    k->te_share = o->te_share;
    k->psi = psi;
    k->wake = o->wake;
    k->core = o->core;
    k->junction_core = o->junction_core;
    if (o->junction != TT_UVLM_JFLAT) k->aoa = o->aoa;
    k->ninc = ns;
    if (!(k->inc = calloc((size_t)ns, sizeof *k->inc))) return 0;
    for (int i = 0; inc && i < ns; i++) k->inc[i] = inc[i];
    return 1;
}

/* The same lattice and options; geo: whatever the structure and modes. */
static int key_eq_geo(const cache_key *a, const cache_key *b, int geo)
{
    if (!geo && (a->revision != b->revision || a->nmodes != b->nmodes || a->psi != b->psi)) return 0;
    if (a->aero_revision != b->aero_revision || a->floor != b->floor ||
        a->junction != b->junction || a->chordwise != b->chordwise ||
        a->te_share != b->te_share || a->ninc != b->ninc || a->wake != b->wake || a->core != b->core ||
        a->junction_core != b->junction_core || a->aoa != b->aoa)
        return 0;
    for (int i = 0; i < a->ninc; i++)
        if (a->inc[i] != b->inc[i]) return 0;
    return 1;
}

static int key_eq(const cache_key *a, const cache_key *b) { return key_eq_geo(a, b, 0); }

/* The flat junction's lattice whatever the incidences: its vertices do not
 * move (only the onset normals of Bv and Fd turn), so the geometric part
 * of another incidence is this one's. */
static int key_eq_flat(const cache_key *a, const cache_key *b)
{
    if (a->junction != TT_UVLM_JFLAT || b->junction != TT_UVLM_JFLAT) return 0;
    cache_key t = *b;
    t.inc = a->inc;
    return a->ninc == b->ninc && key_eq_geo(a, &t, 1);
}

/* A copy of the geometric matrices of G (tt_uvlm_geo_build takes them
 * over), or NULL. */
static tt_uvlm_geo *geo_copy(const tt_uvlm_geo *G)
{
    if (!G || !G->A0 || !G->A0w || !G->A0i || !G->Si || !G->XY) return NULL;
    tt_uvlm_geo *D = calloc(1, sizeof *D);
    if (!D) return NULL;
    D->A0 = tt_mat_copy(G->A0);
    D->A0w = tt_mat_copy(G->A0w);
    D->A0i = tt_mat_copy(G->A0i);
    D->Si = tt_mat_copy(G->Si);
    D->XY = tt_mat_copy(G->XY);
    if (!D->A0 || !D->A0w || !D->A0i || !D->Si || !D->XY) {
        tt_uvlm_geo_free(D);
        return NULL;
    }
    return D;
}

/* The entry for key, after dropping the entries of other geometries
 * (aero_revision) and, when none is found, the geometric part of an entry
 * of an older structure for the same lattice moved into *donor (its entry
 * dropped: its modes are gone). */
static cache_entry *cache_find(tt_model *m, const cache_key *key, tt_uvlm_geo **donor)
{
    tt_model_slot *slot = tt_model_slot_of(m, "uvlm");
    uvlm_cache *c = slot ? slot->data : NULL;
    *donor = NULL;
    if (!c) return NULL;
    for (int i = c->n - 1; i >= 0; i--)
        if (c->e[i].key.aero_revision != m->aero_revision) cache_drop(c, i);
    for (int i = 0; i < c->n; i++)
        if (key_eq(&c->e[i].key, key)) return &c->e[i];
    for (int i = c->n - 1; i >= 0; i--) {
        if (c->e[i].key.revision == m->revision || !key_eq_geo(&c->e[i].key, key, 1)) continue;
        *donor = c->e[i].geo;
        c->e[i].geo = NULL;
        cache_drop(c, i);
        c->geo_reused++;
        return NULL;
    }
    /* the flat junction at another incidence: the geometric part copied,
     * its entry kept (an explorer steps back and forth) */
    for (int i = c->n - 1; i >= 0; i--) {
        if (!key_eq_flat(&c->e[i].key, key) || !(*donor = geo_copy(c->e[i].geo))) continue;
        break;
    }
    return NULL;
}

static double geo_bytes(const tt_uvlm_lattice *lat, int n)
{
    double K = lat->K, Kw = tt_uvlm_nwake(lat);
    return 8.0 * (3 * K * K + 2 * K * Kw + n * Kw + 3.0 * n * K + 3.0 * n * lat->nv);
}

/* Hands modes, md and geo to the cache (which takes the key's incidences);
 * 0 when the cache cannot take them and the caller keeps them. */
static int cache_add(tt_model *m, cache_key *key, tt_uvlm_model *um, const tt_uvlm_opts *o)
{
    double bytes = geo_bytes(um->lat, um->md->n);
    if (bytes > o->cache_bytes) return 0;
    tt_model_slot *slot = tt_model_slot_of(m, "uvlm");
    if (!slot) return 0;
    if (!slot->data) {
        if (!(slot->data = calloc(1, sizeof(uvlm_cache)))) return 0;
        slot->free = cache_free;
    }
    uvlm_cache *c = slot->data;
    double total = bytes;
    for (int i = 0; i < c->n; i++) total += c->e[i].bytes;
    while (c->n > 0 && (c->n == CACHE_MAX || total > o->cache_bytes)) {
        total -= c->e[0].bytes;
        cache_drop(c, 0);
    }
    cache_entry *e = &c->e[c->n++];
    e->key = *key;
    key->inc = NULL;
    e->modes = um->modes;
    e->md = um->md;
    e->geo = um->geo;
    e->bytes = bytes;
    return 1;
}

void tt_uvlm_cache_stats(const tt_model *m, int *entries, unsigned long *geo_reused)
{
    const tt_model_slot *slot = tt_model_slot_of(m, "uvlm");
    const uvlm_cache *c = slot ? slot->data : NULL;
    *entries = c ? c->n : 0;
    *geo_reused = c ? c->geo_reused : 0;
}

void tt_uvlm_model_free(tt_uvlm_model *um)
{
    if (!um) return;
    tt_uvlm_sys_free(um->sys);
    if (!um->cached) {
        tt_uvlm_geo_free(um->geo);
        tt_uvlm_modal_free(um->md);
        tt_modes_free(um->modes);
    }
    tt_uvlm_lattice_free(um->lat);
    free(um);
}

double tt_uvlm_model_bytes(const tt_model *m, int nmodes, const tt_uvlm_opts *o, int statespace)
{
    int ns = tt_aero_nsurfaces(m->aero);
    const tt_surface **sp = malloc(sizeof *sp * (size_t)(ns > 0 ? ns : 1));
    if (!sp) return 0;
    for (int i = 0; i < ns; i++) sp[i] = tt_aero_surface(m->aero, i);
    double K, Kw, N;
    tt_uvlm_lattice_size(sp, ns, o, &K, &Kw, &N);
    free(sp);
    /* the geometric part: A0, A0^-1 and the steady inverse (K x K), A0w and
     * A0^-1 A0w (K x Kw), Fd A0^-1 A0w; the system's stacked wake pieces
     * (N + 2n rows of Kw) and Fw, Fg Y */
    double bytes = 8.0 * (3 * K * K + 2 * K * Kw + (N + 5.0 * nmodes) * Kw);
    /* the convected wake's terms: Dz, DR and Ez over at most mw node rows */
    double mw = N > 0 ? Kw / N : 0;
    if (o->wake_motion) bytes += 8.0 * (K + N + 3.0 * nmodes) * nmodes * mw;
    /* E and A, square in the states gamma, wake, previous gamma, 3n modal
     * and the modal history of the convected wake */
    double nx = 2 * K + Kw + 3.0 * nmodes + (o->wake_motion ? nmodes * mw : 0);
    if (statespace) bytes += 2 * 8.0 * nx * nx;
    return bytes;
}

/* The structure's modes at every lattice vertex, with their quadratic
 * components when psi. */
static int modal_at_lattice(tt_model *m, const tt_surface **sp, tt_uvlm_model *um, int psi, tt_err *err)
{
    const tt_uvlm_lattice *lat = um->lat;
    int n = um->modes->n, nv = lat->nv, rc;
    um->md = tt_uvlm_modal_alloc(n, nv, psi);
    if (!um->md) return TT_ERR(err, TT_ENOMEM, "out of memory");
    for (int j = 0; j < n; j++) um->md->omega[j] = um->modes->omega[j];
    for (int s = 0; s < lat->nsurf; s++) {
        const tt_uvlm_surf *ls = &lat->s[s];
        tt_attach at = sp[ls->src]->attach;
        int nvs = (ls->M + 1) * (ls->N + 1);
        for (int v = ls->v0; v < ls->v0 + nvs; v++) {
            const double *p = lat->zeta + 3 * v;
            for (int j = 0; j < n; j++) {
                double th[3];
                if ((rc = tt_modes_point(m->st, um->modes, j, at, p, um->md->u + 3 * ((size_t)j * nv + v), th, err)))
                    return rc;
            }
            if (um->md->psi)
                for (int j = 0; j < n; j++)
                    for (int k = j; k < n; k++) {
                        double *a = um->md->psi + 3 * (((size_t)j * n + k) * nv + v);
                        if ((rc = tt_modes_quadratic(m->st, um->modes, j, k, at, p, a, err))) return rc;
                        memcpy(um->md->psi + 3 * (((size_t)k * n + j) * nv + v), a, 3 * sizeof(double));
                    }
        }
    }
    return TT_OK;
}

int tt_uvlm_model_build(tt_model *m, int nmodes, const double *incidence, const double *damp,
                        const tt_uvlm_opts *o, tt_uvlm_model **out, tt_err *err)
{
    int rc;
    *out = NULL;
    int ns = tt_aero_nsurfaces(m->aero);
    if (ns <= 0) return TT_ERR(err, TT_EINVAL, "the model has no surfaces");
    if (nmodes < 1) return TT_ERR(err, TT_EINVAL, "nmodes must be at least 1 (got %d)", nmodes);
    if ((rc = tt_aero_resolve(m->aero, m->st, err))) return rc;
    tt_uvlm_model *um = calloc(1, sizeof *um);
    const tt_surface **sp = malloc(sizeof *sp * (size_t)ns);
    cache_key key = {0};
    tt_uvlm_geo *donor = NULL;
    if (!um || !sp) { free(um); free(sp); return TT_ERR(err, TT_ENOMEM, "out of memory"); }
    for (int i = 0; i < ns; i++) sp[i] = tt_aero_surface(m->aero, i);
    if ((rc = tt_uvlm_lattice_build(sp, ns, incidence, o, &um->lat, err))) goto fail;
    int loaded = o->aoa != 0.0;
    for (int i = 0; incidence && i < ns; i++) loaded |= incidence[i] != 0.0;
    int psi = o->quadratic && loaded;
    if (!key_fill(&key, m, nmodes, ns, incidence, o, psi)) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto fail; }
    cache_entry *e = o->cache ? cache_find(m, &key, &donor) : NULL;
    if (e) {
        um->modes = e->modes;
        um->md = e->md;
        um->geo = e->geo;
        um->cached = 1;
    } else {
        if ((rc = tt_modes_compute(m->st, nmodes, &um->modes, err)) ||
            (rc = modal_at_lattice(m, sp, um, psi, err)) ||
            (rc = tt_uvlm_geo_build(um->lat, um->md, o, donor, &um->geo, err)))
            goto fail;
        tt_uvlm_geo_free(donor);
        donor = NULL;
        um->cached = o->cache && cache_add(m, &key, um, o);
    }
    for (int j = 0; j < um->md->n; j++) um->md->damp[j] = damp ? damp[j] : 0.0;
    if ((rc = tt_uvlm_linearise_geo(um->lat, um->md, o, um->geo, &um->sys, err))) goto fail;
    free(key.inc);
    free(sp);
    *out = um;
    return TT_OK;
fail:
    tt_uvlm_geo_free(donor);
    free(key.inc);
    free(sp);
    tt_uvlm_model_free(um);
    return rc;
}
