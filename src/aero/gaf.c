/* Generalised aerodynamic forces of the standard DLM for a model's modes,
 * cached per model revision, modes, Mach, toggles and k (tables over k are
 * core/qtab.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"
#ifdef _OPENMP
#include <omp.h>
#endif

/* ---- cache ---------------------------------------------------------------- */

typedef struct gaf_entry {
    unsigned long revision;
    unsigned long long modes_hash;
    int nmodes;
    tt_aero_opts o;         /* incidence pointer cleared; values in inc[] */
    double inc[16];
    int ninc;
    double k;
    tt_cmat *Q;
} gaf_entry;

/* The factors of A(k), which depend on the aerodynamic geometry alone:
 * keyed like a GAF but by the model's aero_revision and without modes, so
 * that an edit of the structure keeps them (ttail-methods(7) 3.9). The full
 * factors lu, or those of the two halves of mirror-symmetric boxes. */
typedef struct lu_entry {
    gaf_entry key;          /* revision = aero_revision, modes_hash = nmodes = 0, Q = NULL */
    tt_clu *lu, *lus, *lua;
    double bytes;
} lu_entry;

struct tt_gaf_cache {
    int n, cap;
    gaf_entry *e;
    int nlu, caplu;
    lu_entry *lu;
    double lu_bytes;
    unsigned long lu_hits, lu_misses;
};

#define GAF_CACHE_MAX 512
/* Memory for the kept factors, the oldest dropped first. */
#define GAF_LU_CACHE_BYTES (128.0 * 1024 * 1024)

/* Boxes are mirror images in y = 0 when their points agree to this
 * fraction of the model's size and their unit normals to this: a mesh
 * built symmetric agrees to rounding (1e-16), a deliberately asymmetric
 * one by far more. Areas agree to tol^2 TT_MIRROR_AREA, this fraction of
 * the size squared (the literal 1 / TT_MIRROR_TOL, as the test was). */
static const double TT_MIRROR_TOL = 1e-13;
static const double TT_MIRROR_AREA = 1e13;

static void lu_entry_free(lu_entry *e)
{
    tt_clu_free(e->lu);
    tt_clu_free(e->lus);
    tt_clu_free(e->lua);
}

void tt_gaf_cache_free(struct tt_gaf_cache *c)
{
    if (!c) return;
    for (int i = 0; i < c->n; i++) tt_cmat_free(c->e[i].Q);
    for (int i = 0; i < c->nlu; i++) lu_entry_free(&c->lu[i]);
    free(c->e);
    free(c->lu);
    free(c);
}

/* The cache key holds the incidences by value; models with more surfaces
 * than inc[] holds are not cached. */
static int key_fill(gaf_entry *e, unsigned long rev, unsigned long long mh, int nmodes,
                    const tt_aero_opts *o, double k)
{
    memset(e, 0, sizeof *e);
    e->revision = rev;
    e->modes_hash = mh;
    e->nmodes = nmodes;
    if (o) e->o = *o;
    e->o.incidence = NULL;
    e->ninc = o ? o->nincidence : 0;
    if (e->ninc > 16) return 0;
    for (int i = 0; i < e->ninc; i++) e->inc[i] = o->incidence ? o->incidence[i] : 0;
    e->o.nincidence = 0;
    e->k = k;
    return 1;
}

static int key_eq(const gaf_entry *a, const gaf_entry *b)
{
    if (a->revision != b->revision || a->modes_hash != b->modes_hash || a->nmodes != b->nmodes ||
        a->k != b->k || a->ninc != b->ninc)
        return 0;
    if (a->o.mach != b->o.mach || a->o.floor != b->o.floor || a->o.quartic != b->o.quartic ||
        a->o.aoa != b->o.aoa || a->o.ysym != b->o.ysym)
        return 0;
    for (int i = 0; i < a->ninc; i++)
        if (a->inc[i] != b->inc[i]) return 0;
    return 1;
}

static const tt_cmat *cache_find(tt_aero *a, const gaf_entry *key, unsigned long rev)
{
    struct tt_gaf_cache *c = a->cache;
    if (!c) return NULL;
    /* a model edit invalidates everything */
    int w = 0;
    for (int i = 0; i < c->n; i++) {
        if (c->e[i].revision != rev) { tt_cmat_free(c->e[i].Q); continue; }
        c->e[w++] = c->e[i];
    }
    c->n = w;
    for (int i = 0; i < c->n; i++)
        if (key_eq(&c->e[i], key)) return c->e[i].Q;
    return NULL;
}

static void cache_add(tt_aero *a, const gaf_entry *key, const tt_cmat *Q)
{
    if (!a->cache && !(a->cache = calloc(1, sizeof *a->cache))) return;
    struct tt_gaf_cache *c = a->cache;
    if (c->n == GAF_CACHE_MAX) {   /* drop the oldest */
        tt_cmat_free(c->e[0].Q);
        memmove(c->e, c->e + 1, (size_t)(c->n - 1) * sizeof *c->e);
        c->n--;
    }
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 16;
        gaf_entry *ne = realloc(c->e, (size_t)cap * sizeof *ne);
        if (!ne) return;
        c->e = ne;
        c->cap = cap;
    }
    tt_cmat *copy = tt_cmat_copy(Q);
    if (!copy) return;
    c->e[c->n] = *key;
    c->e[c->n++].Q = copy;
}

static void lu_drop(struct tt_gaf_cache *c, int i)
{
    c->lu_bytes -= c->lu[i].bytes;
    lu_entry_free(&c->lu[i]);
    memmove(c->lu + i, c->lu + i + 1, (size_t)(c->nlu - i - 1) * sizeof *c->lu);
    c->nlu--;
}

/* The kept factors for key (whose revision is the aero_revision), after
 * dropping those of other geometries. */
static const lu_entry *lu_find(tt_aero *a, const gaf_entry *key)
{
    if (!a->cache && !(a->cache = calloc(1, sizeof *a->cache))) return NULL;
    struct tt_gaf_cache *c = a->cache;
    for (int i = c->nlu - 1; i >= 0; i--)
        if (c->lu[i].key.revision != key->revision) lu_drop(c, i);
    for (int i = 0; i < c->nlu; i++)
        if (key_eq(&c->lu[i].key, key)) { c->lu_hits++; return &c->lu[i]; }
    c->lu_misses++;
    return NULL;
}

/* Keeps the factors (the cache owns them when it returns 1). */
static int lu_add(tt_aero *a, const gaf_entry *key, tt_clu *lu, tt_clu *lus, tt_clu *lua)
{
    double bytes = 0;
    tt_clu *f[3] = { lu, lus, lua };
    for (int i = 0; i < 3; i++)
        if (f[i]) bytes += 16.0 * f[i]->n * f[i]->n;
    if (bytes > GAF_LU_CACHE_BYTES) return 0;
    if (!a->cache && !(a->cache = calloc(1, sizeof *a->cache))) return 0;
    struct tt_gaf_cache *c = a->cache;
    while (c->nlu > 0 && c->lu_bytes + bytes > GAF_LU_CACHE_BYTES) lu_drop(c, 0);
    if (c->nlu == c->caplu) {
        int cap = c->caplu ? 2 * c->caplu : 16;
        lu_entry *ne = realloc(c->lu, (size_t)cap * sizeof *ne);
        if (!ne) return 0;
        c->lu = ne;
        c->caplu = cap;
    }
    c->lu[c->nlu++] = (lu_entry){ *key, lu, lus, lua, bytes };
    c->lu_bytes += bytes;
    return 1;
}

void tt_aero_lu_cache_stats(const tt_aero *a, int *held, unsigned long *hits, unsigned long *misses)
{
    const struct tt_gaf_cache *c = a->cache;
    *held = c ? c->nlu : 0;
    *hits = c ? c->lu_hits : 0;
    *misses = c ? c->lu_misses : 0;
}

int tt_aero_lu_kept(const tt_aero_src *m, const tt_boxes *b, double kdim, const tt_aero_opts *o,
                    const tt_clu **lu, tt_clu **own, tt_err *err)
{
    *lu = NULL;
    *own = NULL;
    gaf_entry key;
    /* nmodes -1: the full factors of A (not of A^T or its halves), at kdim */
    int keyed = key_fill(&key, m->aero_revision, 0, -1, o, kdim);
    const lu_entry *e = keyed ? lu_find(m->aero, &key) : NULL;
    if (e) { *lu = e->lu; return TT_OK; }
    tt_clu *f = tt_clu_alloc(b->n);
    if (!f) return TT_ERR(err, TT_ENOMEM, "out of memory");
    int rc = tt_dlm_ajj(b, kdim, o, f->A, err);
    if (!rc) rc = tt_clu_factor(f, err);
    if (rc) { tt_clu_free(f); return rc; }
    if (!(keyed && lu_add(m->aero, &key, f, NULL, NULL))) *own = f;
    *lu = f;
    return TT_OK;
}

/* The right-hand sides X = W1 + i kdim W2 and the load weights L
 * (ttail-methods(7) 3.9), both n x nmodes. */
static void gaf_rhs(const tt_boxes *b, const tt_boxmodes *bm, double kdim, const tt_mat *W1,
                    const tt_mat *W2, tt_cmat *X, tt_cmat *L)
{
    int n = b->n;
    tt_aero_normalwash(b, bm, (tt_mat *)W1, (tt_mat *)W2);
    for (int h = 0; h < bm->nmodes; h++)
        for (int j = 0; j < n; j++) {
            TT_AT(X, j, h) = TT_AT(W1, j, h) + I * kdim * TT_AT(W2, j, h);
            /* generalised force weights: area times the load point's motion along N */
            TT_AT(L, j, h) = b->area[j] * tt_v3_dot(b->normal[j], bm->ul[(size_t)h * n + j]);
        }
}

/* Mirror-symmetric boxes (tt_aero_gaf): the factors of the symmetric and
 * antisymmetric halves of A (of their transposes: the rows of A are
 * assembled contiguously), the half set H and the partners. */
typedef struct mirror {
    int nh;
    const int *H, *sig;
    const tt_clu *lus, *lua;
} mirror;

/* Q = -L^T A^-1 X with A^-1 by the full factors lu (of A when op is 'N',
 * of A^T when 'T') or by the two halves
 * of mr: x_H = s + a, x_sigma(H) = s - a with A_s s = (w_H + w_sigma(H)) / 2,
 * A_a a = (w_H - w_sigma(H)) / 2. */
static int gaf_solve_rhs(const tt_boxes *b, const tt_boxmodes *bm, const tt_clu *lu, char op,
                         const mirror *mr, double kdim, tt_cmat **Q, tt_err *err)
{
    *Q = NULL;
    int n = b->n, nm = bm->nmodes, nh = mr ? mr->nh : 0;
    tt_mat *W1 = tt_mat_alloc(n, nm), *W2 = tt_mat_alloc(n, nm);
    tt_cmat *X = tt_cmat_alloc(n, nm), *L = tt_cmat_alloc(n, nm), *R = tt_cmat_alloc(nm, nm);
    tt_cmat *S = mr ? tt_cmat_alloc(nh, nm) : NULL, *D = mr ? tt_cmat_alloc(nh, nm) : NULL;
    int rc = TT_OK;
    if (!W1 || !W2 || !X || !L || !R || (mr && (!S || !D))) {
        rc = TT_ERR(err, TT_ENOMEM, "out of memory");
        goto done;
    }
    gaf_rhs(b, bm, kdim, W1, W2, X, L);
    if (!mr) {
        if ((rc = tt_clu_solve(lu, op, X, err))) goto done;
    } else {
        for (int h = 0; h < nm; h++)
            for (int i = 0; i < nh; i++) {
                double complex p = TT_AT(X, mr->H[i], h), q = TT_AT(X, mr->sig[mr->H[i]], h);
                TT_AT(S, i, h) = 0.5 * (p + q);
                TT_AT(D, i, h) = 0.5 * (p - q);
            }
        if ((rc = tt_clu_solve(mr->lus, 'T', S, err)) || (rc = tt_clu_solve(mr->lua, 'T', D, err))) goto done;
        for (int h = 0; h < nm; h++)
            for (int i = 0; i < nh; i++) {
                TT_AT(X, mr->H[i], h) = TT_AT(S, i, h) + TT_AT(D, i, h);
                TT_AT(X, mr->sig[mr->H[i]], h) = TT_AT(S, i, h) - TT_AT(D, i, h);
            }
    }
    /* dcp = Qjj w = -A^-1 w */
    tt_linalg_zgemm('T', 'N', -1, L, X, 0, R);
    *Q = R;
    R = NULL;
done:
    tt_mat_free(W1); tt_mat_free(W2); tt_cmat_free(X); tt_cmat_free(L); tt_cmat_free(R);
    tt_cmat_free(S); tt_cmat_free(D);
    return rc;
}

int tt_aero_gaf_from_lu(const tt_boxes *b, const tt_boxmodes *bm, const tt_clu *lu, double kdim,
                        tt_cmat **Q, tt_err *err)
{
    *Q = NULL;
    if (lu->n != b->n) return TT_ERR(err, TT_EINVAL, "LU factors must be %d x %d", b->n, b->n);
    return gaf_solve_rhs(b, bm, lu, 'N', NULL, kdim, Q, err);
}

static int near3(const double a[3], const double b[3], double tol)
{
    return fabs(a[0] - b[0]) <= tol && fabs(a[1] + b[1]) <= tol && fabs(a[2] - b[2]) <= tol;
}

/* Boxes i and j mirror each other in y = 0: points and normal reflected,
 * the doublet line's ends swapped. */
static int mirrored(const tt_boxes *b, int i, int j, double tol)
{
    return near3(b->ctrl[i], b->ctrl[j], tol) && near3(b->normal[i], b->normal[j], TT_MIRROR_TOL) &&
           near3(b->P1[i], b->P3[j], tol) && near3(b->P3[i], b->P1[j], tol) &&
           near3(b->load[i], b->load[j], tol) && fabs(b->dx[i] - b->dx[j]) <= tol &&
           fabs(b->area[i] - b->area[j]) <= tol * tol * TT_MIRROR_AREA;
}

/* The mirror partner of every box, or NULL when the boxes are not mirror
 * symmetric in y = 0 to TT_MIRROR_TOL of the model's size, or a box is its own
 * mirror (a fin in the plane). A then commutes with the exchange of
 * partners and splits into two halves (ttail-methods(7) 3.8). */
static int *mirror_partners(const tt_boxes *b, const tt_aero_opts *o)
{
    int n = b->n;
    if (n < 2 || n % 2 || (o && o->ysym)) return NULL;
    double scale = 0;
    for (int j = 0; j < n; j++)
        for (int c = 0; c < 3; c++) scale = fmax(scale, fabs(b->ctrl[j][c]));
    double tol = TT_MIRROR_TOL * (scale > 0 ? scale : 1);
    int *sig = malloc((size_t)n * sizeof *sig);
    if (!sig) return NULL;
    for (int j = 0; j < n; j++) sig[j] = -1;
    for (int j = 0; j < n; j++) {
        if (sig[j] >= 0) continue;
        int found = -1;
        for (int i = j + 1; i < n && found < 0; i++)
            if (sig[i] < 0 && mirrored(b, i, j, tol)) found = i;
        if (found < 0) { free(sig); return NULL; }
        sig[j] = found;
        sig[found] = j;
    }
    return sig;
}

/* The default memory for a batch of AICs. Small on purpose: a batch saves
 * only the k-independent passes (a few per cent), while every fresh page
 * costs a page fault on first touch, and the batch's matrices are reused
 * for every batch of the call. */
#define GAF_BATCH_BYTES (4.0 * 1024 * 1024)

int tt_aero_gaf_batch(int n, int nk, const tt_aero_opts *o)
{
    int given = o && o->batch_bytes > 0;
    double per = 16.0 * n * n;
    double c = floor((given ? o->batch_bytes : GAF_BATCH_BYTES) / (per > 0 ? per : 1));
#ifdef _OPENMP
    /* by default one AIC per thread at least: their LUs run side by side */
    if (!given && c < omp_get_max_threads()) c = omp_get_max_threads();
#endif
    return c < 1 ? 1 : (c > nk ? nk : (int)c);
}

/* Below this many boxes the factorisations of a batch run one after the
 * other: a team costs more than an LU of that size. */
#define GAF_PARALLEL_LU_MIN 200

/* Work space of one batch: per AIC the full factors lu, or for mirror-
 * symmetric boxes the rows H of A (R, nh x n row-major) and the factors of
 * its symmetric and antisymmetric halves. */
typedef struct gaf_ws {
    int nb, nh;
    int *sig, *H;
    tt_clu **lu, **lus, **lua;
    tt_cmat **Rm;           /* storage of R */
    double complex **R;
    double complex **A;     /* per AIC: A^T (column-major), the storage of lu */
    tt_cmat **Qb;
    tt_err *errs;
    double *kd;
} gaf_ws;

static void ws_free(gaf_ws *w)
{
    for (int i = 0; i < w->nb; i++) {
        if (w->lu) tt_clu_free(w->lu[i]);
        if (w->lus) tt_clu_free(w->lus[i]);
        if (w->lua) tt_clu_free(w->lua[i]);
        if (w->Rm) tt_cmat_free(w->Rm[i]);
    }
    free(w->sig); free(w->H); free(w->lu); free(w->lus); free(w->lua); free(w->Rm); free(w->R);
    free(w->A); free(w->Qb); free(w->errs); free(w->kd);
}

static int ws_alloc(gaf_ws *w, const tt_boxes *b, int nb, const tt_aero_opts *o)
{
    int n = b->n;
    memset(w, 0, sizeof *w);
    w->nb = nb;
    w->sig = mirror_partners(b, o);
    w->A = calloc((size_t)nb, sizeof *w->A);
    w->Qb = calloc((size_t)nb, sizeof *w->Qb);
    w->errs = calloc((size_t)nb, sizeof *w->errs);
    w->kd = calloc((size_t)nb, sizeof *w->kd);
    int ok = w->A && w->Qb && w->errs && w->kd;
    if (ok && w->sig) {
        w->nh = n / 2;
        w->H = malloc((size_t)w->nh * sizeof *w->H);
        w->lus = calloc((size_t)nb, sizeof *w->lus);
        w->lua = calloc((size_t)nb, sizeof *w->lua);
        w->R = calloc((size_t)nb, sizeof *w->R);
        w->Rm = calloc((size_t)nb, sizeof *w->Rm);
        ok = w->H && w->lus && w->lua && w->R && w->Rm;
        for (int j = 0, h = 0; ok && j < n; j++)
            if (j < w->sig[j]) w->H[h++] = j;
        for (int i = 0; ok && i < nb; i++)
            ok = (w->lus[i] = tt_clu_alloc(w->nh)) && (w->lua[i] = tt_clu_alloc(w->nh)) &&
                 (w->Rm[i] = tt_cmat_alloc_huge(n, w->nh)) && (w->R[i] = w->Rm[i]->a);
    } else if (ok) {
        ok = (w->lu = calloc((size_t)nb, sizeof *w->lu)) != NULL;
        for (int i = 0; ok && i < nb; i++) {
            ok = (w->lu[i] = tt_clu_alloc(n)) != NULL;
            if (ok) w->A[i] = w->lu[i]->A->a;
        }
    }
    return ok ? 0 : -1;
}

/* The halves of A from its rows H: A_s = A(H, H) + A(H, sigma(H)),
 * A_a = A(H, H) - A(H, sigma(H)), stored transposed (row after row). */
static void halves(const gaf_ws *w, int i, int n)
{
    int nh = w->nh;
    double complex *As = w->lus[i]->A->a, *Aa = w->lua[i]->A->a;
    for (int ii = 0; ii < nh; ii++) {
        const double complex *R = w->R[i] + (size_t)ii * n;
        for (int jj = 0; jj < nh; jj++) {
            int cj = w->H[jj];
            double complex p = R[cj], q = R[w->sig[cj]];
            As[jj + (size_t)ii * nh] = p + q;
            Aa[jj + (size_t)ii * nh] = p - q;
        }
    }
}

/* Factor the c AICs of a batch and solve for the GAFs, w->Qb[i] at
 * w->kd[i]. Each factorisation and solve is sequential (single-threaded
 * BLAS), so the results do not depend on how the batch is spread over
 * threads. Returns the first failing index, or -1. */
static int batch_solve(const tt_boxes *b, const tt_boxmodes *bm, gaf_ws *w, int c, int done0,
                       int total, const tt_progress *pg)
{
    int done = done0, size = w->sig ? w->nh : b->n;
    #pragma omp parallel for schedule(dynamic, 1) if (c > 1 && size >= GAF_PARALLEL_LU_MIN)
    for (int i = 0; i < c; i++) {
        tt_err *e = &w->errs[i];
        e->code = TT_OK;
        if (tt_interrupt_pending()) { TT_ERR(e, TT_EINTR, "interrupted"); continue; }
        if (w->sig) {
            halves(w, i, b->n);
            mirror mr = { w->nh, w->H, w->sig, w->lus[i], w->lua[i] };
            if (!tt_clu_factor(w->lus[i], e) && !tt_clu_factor(w->lua[i], e))
                gaf_solve_rhs(b, bm, NULL, 'T', &mr, w->kd[i], &w->Qb[i], e);
        } else if (!tt_clu_factor(w->lu[i], e)) {
            gaf_solve_rhs(b, bm, w->lu[i], 'T', NULL, w->kd[i], &w->Qb[i], e);
        }
        #pragma omp critical (tt_gaf_progress)
        tt_progress_report(pg, "GAFs", ++done, total);
    }
    for (int i = 0; i < c; i++)
        if (w->errs[i].code) return i;
    return -1;
}

/* Hands the factors of batch slot i to the model's kept factors (key at
 * kdim of the slot), with fresh ones in the slot for the next batch; when
 * that cannot be done the slot keeps its own. */
static void keep_factors(tt_aero *a, gaf_ws *w, int i, int n, const gaf_entry *key)
{
    if (w->sig) {
        tt_clu *s = tt_clu_alloc(w->nh), *d = tt_clu_alloc(w->nh);
        if (s && d && lu_add(a, key, NULL, w->lus[i], w->lua[i])) {
            w->lus[i] = s;
            w->lua[i] = d;
            return;
        }
        tt_clu_free(s);
        tt_clu_free(d);
    } else {
        tt_clu *f = tt_clu_alloc(n);
        if (f && lu_add(a, key, w->lu[i], NULL, NULL)) {
            w->lu[i] = f;
            w->A[i] = f->A->a;
            return;
        }
        tt_clu_free(f);
    }
}

/* GAFs at the k[idx[i]], i < nu, not found in the cache: from the kept
 * factors of A(k) where the geometry has them, else AICs assembled a batch
 * at a time (only the rows H for mirror-symmetric boxes), each factored
 * once, solved for the modes and its factors kept. */
static int gaf_solve(const tt_aero_src *m, const tt_boxes *b, const tt_boxmodes *bm, const double *k,
                     const int *idx, int nu, const tt_aero_opts *opts, unsigned long long mh,
                     tt_cmat **Q, tt_err *err)
{
    int rc = TT_OK, nm = 0, done = 0;
    int *miss = malloc((size_t)nu * sizeof *miss);
    gaf_ws w;
    memset(&w, 0, sizeof w);
    if (!miss) return TT_ERR(err, TT_ENOMEM, "out of memory");
    int nb = tt_aero_gaf_batch(b->n, nu, opts);
    if (ws_alloc(&w, b, nb, opts)) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    const tt_progress *pg = opts ? &opts->progress : NULL;
    tt_progress_report(pg, "GAFs", 0, nu);
    for (int i = 0; i < nu; i++) {
        gaf_entry lk, key;
        const lu_entry *e = key_fill(&lk, m->aero_revision, 0, 0, opts, k[idx[i]])
                                ? lu_find(m->aero, &lk) : NULL;
        if (!e || (!e->lu && !w.sig)) { miss[nm++] = idx[i]; continue; }
        mirror mr = { w.nh, w.H, w.sig, e->lus, e->lua };
        if ((rc = gaf_solve_rhs(b, bm, e->lu, 'T', e->lu ? NULL : &mr, k[idx[i]] / m->bref, &Q[idx[i]], err)))
            goto done;
        if (key_fill(&key, m->revision, mh, bm->nmodes, opts, k[idx[i]])) cache_add(m->aero, &key, Q[idx[i]]);
        tt_progress_report(pg, "GAFs", ++done, nu);
    }
    for (int i0 = 0; i0 < nm; i0 += nb) {
        int c = nm - i0 < nb ? nm - i0 : nb;
        for (int i = 0; i < c; i++) w.kd[i] = k[miss[i0 + i]] / m->bref;
        /* the rows of A, contiguous: A^T column-major */
        rc = w.sig ? tt_dlm_rows_list(b, w.H, w.nh, w.kd, c, opts, w.R, err)
                   : tt_dlm_rows_list(b, NULL, b->n, w.kd, c, opts, w.A, err);
        if (rc) goto done;
        int bad = batch_solve(b, bm, &w, c, done + i0, nu, pg);
        for (int i = 0; i < c; i++) {
            Q[miss[i0 + i]] = w.Qb[i];
            w.Qb[i] = NULL;
        }
        if (bad >= 0) { *err = w.errs[bad]; rc = err->code; goto done; }
        for (int i = 0; i < c; i++) {
            gaf_entry key, lk;
            if (key_fill(&key, m->revision, mh, bm->nmodes, opts, k[miss[i0 + i]]))
                cache_add(m->aero, &key, Q[miss[i0 + i]]);
            if (key_fill(&lk, m->aero_revision, 0, 0, opts, k[miss[i0 + i]]))
                keep_factors(m->aero, &w, i, b->n, &lk);
        }
    }
done:
    free(miss);
    ws_free(&w);
    return rc;
}

int tt_aero_gaf(const tt_aero_src *m, const struct tt_modes *md, int nmodes,
                const double *k, int nk, const tt_aero_opts *opts, tt_cmat **Q, tt_err *err)
{
    for (int i = 0; i < nk; i++) Q[i] = NULL;
    tt_aero *a = m->aero;
    if (nmodes < 1 || nmodes > md->n)
        return TT_ERR(err, TT_EINVAL, "nmodes must be in 1..%d (got %d)", md->n, nmodes);
    double M = opts ? opts->mach : 0;
    if (!(M >= 0 && M < 1))
        return TT_ERR(err, TT_EINVAL, "mach must be in [0, 1): subsonic only (got %g)", M);
    for (int i = 0; i < nk; i++)
        if (!(k[i] >= 0)) return TT_ERR(err, TT_EINVAL, "k must be >= 0 (got %g)", k[i]);
    if (tt_aero_resolve(a, m->st, err)) return err->code;
    unsigned long long mh = tt_modes_hash(md, nmodes);
    int *idx = malloc((size_t)(nk > 0 ? nk : 1) * sizeof *idx), nu = 0;
    if (!idx) return TT_ERR(err, TT_ENOMEM, "out of memory");
    for (int i = 0; i < nk; i++) {
        gaf_entry key;
        const tt_cmat *c = key_fill(&key, m->revision, mh, nmodes, opts, k[i])
                               ? cache_find(a, &key, m->revision) : NULL;
        if (c && !(Q[i] = tt_cmat_copy(c))) { TT_ERR(err, TT_ENOMEM, "out of memory"); goto fail; }
        if (!c) idx[nu++] = i;
    }
    if (nu) {
        tt_boxes *b = NULL;
        tt_boxmodes *bm = NULL;
        int rc = tt_aero_boxes(a, opts, &b, err) || tt_aero_spline(a, m->st, b, md, nmodes, &bm, err) ||
                 gaf_solve(m, b, bm, k, idx, nu, opts, mh, Q, err);
        tt_boxes_free(b);
        tt_boxmodes_free(bm);
        if (rc) goto fail;
    }
    free(idx);
    return TT_OK;
fail:
    free(idx);
    for (int i = 0; i < nk; i++) { tt_cmat_free(Q[i]); Q[i] = NULL; }
    return err->code;
}
