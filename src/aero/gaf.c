/* Generalised aerodynamic forces of the standard DLM for a model's modes,
 * cached per model revision, modes, Mach, toggles and k (tables over k are
 * core/qtab.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "aero_priv.h"
#include "core/model.h"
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

struct tt_gaf_cache {
    int n, cap;
    gaf_entry *e;
};

#define GAF_CACHE_MAX 512

void tt_gaf_cache_free(struct tt_gaf_cache *c)
{
    if (!c) return;
    for (int i = 0; i < c->n; i++) tt_cmat_free(c->e[i].Q);
    free(c->e);
    free(c);
}

static unsigned long long hash_bytes(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *s = p;
    for (size_t i = 0; i < n; i++) { h ^= s[i]; h *= 1099511628211ULL; }
    return h;
}

static unsigned long long modes_hash(const tt_modes *md, int nmodes)
{
    unsigned long long h = 14695981039346656037ULL;
    h = hash_bytes(h, &md->nnodes, sizeof md->nnodes);
    h = hash_bytes(h, md->omega, (size_t)nmodes * sizeof(double));
    h = hash_bytes(h, md->phi->a, (size_t)md->phi->rows * (size_t)nmodes * sizeof(double));
    return h;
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

int tt_aero_gaf_from_lu(const tt_boxes *b, const tt_boxmodes *bm, const tt_clu *lu, double kdim,
                        tt_cmat **Q, tt_err *err)
{
    *Q = NULL;
    int n = b->n, nm = bm->nmodes;
    if (lu->n != n) return TT_ERR(err, TT_EINVAL, "LU factors must be %d x %d", n, n);
    tt_mat *W1 = tt_mat_alloc(n, nm), *W2 = tt_mat_alloc(n, nm);
    tt_cmat *X = tt_cmat_alloc(n, nm), *L = tt_cmat_alloc(n, nm), *R = tt_cmat_alloc(nm, nm);
    int rc = TT_OK;
    if (!W1 || !W2 || !X || !L || !R) {
        rc = TT_ERR(err, TT_ENOMEM, "out of memory");
        goto done;
    }
    tt_aero_normalwash(b, bm, W1, W2);
    for (int h = 0; h < nm; h++)
        for (int j = 0; j < n; j++) {
            TT_AT(X, j, h) = TT_AT(W1, j, h) + I * kdim * TT_AT(W2, j, h);
            /* generalised force weights: area times the load point's motion along N */
            TT_AT(L, j, h) = b->area[j] * tt_v3_dot(b->normal[j], bm->ul[(size_t)h * n + j]);
        }
    /* dcp = Qjj w = -A^-1 w */
    if ((rc = tt_clu_solve(lu, 'N', X, err))) goto done;
    tt_linalg_zgemm('T', 'N', -1, L, X, 0, R);
    *Q = R;
    R = NULL;
done:
    tt_mat_free(W1); tt_mat_free(W2); tt_cmat_free(X); tt_cmat_free(L); tt_cmat_free(R);
    return rc;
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

/* Factor the c AICs of a batch and solve for the GAFs, Q[i] at kd[i]. Each
 * factorisation and solve is sequential (single-threaded BLAS), so the
 * results do not depend on how the batch is spread over threads. */
static int batch_solve(const tt_boxes *b, const tt_boxmodes *bm, tt_clu **lu, const double *kd,
                       int c, int done0, int total, const tt_progress *pg, tt_cmat **Q, tt_err *errs)
{
    int done = done0;
    #pragma omp parallel for schedule(dynamic, 1) if (c > 1 && b->n >= GAF_PARALLEL_LU_MIN)
    for (int i = 0; i < c; i++) {
        errs[i].code = TT_OK;
        if (tt_interrupt_pending()) { TT_ERR(&errs[i], TT_EINTR, "interrupted"); continue; }
        if (tt_clu_factor(lu[i], &errs[i]) == TT_OK) tt_aero_gaf_from_lu(b, bm, lu[i], kd[i], &Q[i], &errs[i]);
        #pragma omp critical (tt_gaf_progress)
        tt_progress_report(pg, "GAFs", ++done, total);
    }
    for (int i = 0; i < c; i++)
        if (errs[i].code) return i;
    return -1;
}

/* GAFs at the k[idx[i]], i < nu, not found in the cache: AICs assembled a
 * batch at a time, each factored once and solved for the modes. */
static int gaf_solve(const tt_model *m, const tt_boxes *b, const tt_boxmodes *bm, const double *k,
                     const int *idx, int nu, const tt_aero_opts *opts, unsigned long long mh,
                     tt_cmat **Q, tt_err *err)
{
    int nb = tt_aero_gaf_batch(b->n, nu, opts), rc = TT_OK;
    tt_clu **lu = calloc((size_t)nb, sizeof *lu);
    tt_cmat **A = malloc((size_t)nb * sizeof *A), **Qb = calloc((size_t)nb, sizeof *Qb);
    tt_err *errs = calloc((size_t)nb, sizeof *errs);
    double *kd = malloc((size_t)nb * sizeof *kd);
    int ok = lu && A && Qb && errs && kd;
    for (int i = 0; ok && i < nb; i++) {
        ok = (lu[i] = tt_clu_alloc(b->n)) != NULL;
        if (ok) A[i] = lu[i]->A;
    }
    if (!ok) { rc = TT_ERR(err, TT_ENOMEM, "out of memory"); goto done; }
    const tt_progress *pg = opts ? &opts->progress : NULL;
    tt_progress_report(pg, "GAFs", 0, nu);
    for (int i0 = 0; i0 < nu; i0 += nb) {
        int c = nu - i0 < nb ? nu - i0 : nb;
        for (int i = 0; i < c; i++) kd[i] = k[idx[i0 + i]] / m->bref;
        if ((rc = tt_dlm_ajj_list(b, kd, c, opts, A, err))) goto done;
        int bad = batch_solve(b, bm, lu, kd, c, i0, nu, pg, Qb, errs);
        for (int i = 0; i < c; i++) {
            Q[idx[i0 + i]] = Qb[i];
            Qb[i] = NULL;
        }
        if (bad >= 0) { *err = errs[bad]; rc = err->code; goto done; }
        for (int i = 0; i < c; i++) {
            gaf_entry key;
            if (key_fill(&key, m->revision, mh, bm->nmodes, opts, k[idx[i0 + i]]))
                cache_add(m->aero, &key, Q[idx[i0 + i]]);
        }
    }
done:
    for (int i = 0; lu && i < nb; i++) tt_clu_free(lu[i]);
    free(lu); free(A); free(Qb); free(errs); free(kd);
    return rc;
}

int tt_aero_gaf(const struct tt_model *m, const struct tt_modes *md, int nmodes,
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
    unsigned long long mh = modes_hash(md, nmodes);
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
