/* Fast node lookup for model building: a hash grid over node positions and
 * hash tables of node and beam names. A full scan per lookup made adding a
 * beam cost time quadratic in its element count; the results are those of
 * the scan (same tolerance test, lowest matching index). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "structure_priv.h"

/* The grid cell is TT_CELL_TOLS tolerances at the extent it was built for:
 * a query (tolerance at most one cell) visits at most 3 cells per axis, and
 * the grid is rebuilt only when the extent grows by that factor. */
#define TT_CELL_TOLS 1000.0

double tt_index_tol(const tt_struct *st, const double x[3])
{
    return TT_STRUCT_RELTOL * fmax(st->extent, fmax(fabs(x[0]), fmax(fabs(x[1]), fabs(x[2]))));
}

static unsigned long cell_hash(long long i, long long j, long long k)
{
    unsigned long long h = (unsigned long long)i * 73856093ULL ^ (unsigned long long)j * 19349663ULL ^
                           (unsigned long long)k * 83492791ULL;
    return (unsigned long)(h ^ (h >> 29));
}

static unsigned long node_bucket(const tt_index *ix, const double x[3])
{
    return cell_hash((long long)floor(x[0] / ix->h), (long long)floor(x[1] / ix->h),
                     (long long)floor(x[2] / ix->h)) & (unsigned long)(ix->nhead - 1);
}

/* (Re)builds the grid for every node with a cell for the current extent and
 * at least two buckets per node. Without memory for it there is no grid:
 * lookups scan, slower but with the same results. */
static void grid_build(tt_struct *st)
{
    tt_index *ix = &st->ix;
    int nh = 64;
    while (nh < 2 * st->nnodes) nh *= 2;
    int *head = malloc((size_t)nh * sizeof *head);
    int *next = malloc((size_t)(st->capnodes > 0 ? st->capnodes : 1) * sizeof *next);
    free(ix->head);
    free(ix->next);
    if (!head || !next) {
        free(head);
        free(next);
        ix->head = ix->next = NULL;
        return;
    }
    ix->head = head;
    ix->next = next;
    ix->nhead = nh;
    ix->capnext = st->capnodes;
    ix->h = TT_CELL_TOLS * TT_STRUCT_RELTOL * st->extent;
    for (int b = 0; b < nh; b++) head[b] = -1;
    for (int i = 0; i < st->nnodes; i++) {
        unsigned long b = node_bucket(ix, st->nodes[i].x);
        next[i] = head[b];
        head[b] = i;
    }
    ix->ngrid = st->nnodes;
}

void tt_index_add_node(tt_struct *st, int i)
{
    tt_index *ix = &st->ix;
    const double *x = st->nodes[i].x;
    st->extent = fmax(st->extent, fmax(fabs(x[0]), fmax(fabs(x[1]), fabs(x[2]))));
    if (!ix->head || 2 * TT_STRUCT_RELTOL * st->extent > ix->h || 2 * st->nnodes > ix->nhead ||
        st->capnodes > ix->capnext || ix->ngrid != i) {
        grid_build(st);
        return;
    }
    unsigned long b = node_bucket(ix, x);
    ix->next[i] = ix->head[b];
    ix->head[b] = i;
    ix->ngrid = i + 1;
}

void tt_index_truncate(tt_struct *st)
{
    st->extent = 1.0;
    for (int i = 0; i < st->nnodes; i++)
        for (int k = 0; k < 3; k++) st->extent = fmax(st->extent, fabs(st->nodes[i].x[k]));
    free(st->ix.head);
    st->ix.head = NULL;     /* rebuilt by the next addition; lookups scan until then */
    st->ix.ngrid = 0;
}

static int matches(const tt_struct *st, int i, const double x[3], double tol)
{
    const double *y = st->nodes[i].x;
    return fabs(y[0] - x[0]) <= tol && fabs(y[1] - x[1]) <= tol && fabs(y[2] - x[2]) <= tol;
}

int tt_struct_node_at(const tt_struct *st, const double x[3])
{
    const tt_index *ix = &st->ix;
    double tol = tt_index_tol(st, x);
    if (!isfinite(tol)) return -1;
    /* Far outside the grid's range (or no grid): the plain scan. */
    if (!ix->head || ix->ngrid != st->nnodes || 2 * tol > ix->h) {
        for (int i = 0; i < st->nnodes; i++)
            if (matches(st, i, x, tol)) return i;
        return -1;
    }
    /* Twice the tolerance: the cell range then covers every node the
     * tolerance test accepts, whatever the rounding of x +- tol. */
    long long lo[3], hi[3];
    for (int k = 0; k < 3; k++) {
        lo[k] = (long long)floor((x[k] - 2 * tol) / ix->h);
        hi[k] = (long long)floor((x[k] + 2 * tol) / ix->h);
    }
    int best = -1;
    for (long long a = lo[0]; a <= hi[0]; a++)
        for (long long b = lo[1]; b <= hi[1]; b++)
            for (long long c = lo[2]; c <= hi[2]; c++) {
                unsigned long bk = cell_hash(a, b, c) & (unsigned long)(ix->nhead - 1);
                for (int i = ix->head[bk]; i >= 0; i = ix->next[i])
                    if ((best < 0 || i < best) && matches(st, i, x, tol)) best = i;
            }
    return best;
}

/* ---- names ---- */

static unsigned long name_hash(const char *s)
{
    unsigned long h = 2166136261UL;
    for (; *s; s++) h = (h ^ (unsigned char)*s) * 16777619UL;
    return h;
}

static const char *entry_name(const tt_struct *st, int beams, int i)
{
    return beams ? st->beams[i].name : st->nodes[i].name;
}

/* Open addressing: slots hold index + 1, 0 is empty. */
static int name_find(const tt_struct *st, const tt_names *t, int beams, const char *name)
{
    if (!t->cap) return -1;
    unsigned long mask = (unsigned long)t->cap - 1;
    for (unsigned long s = name_hash(name) & mask; t->slot[s]; s = (s + 1) & mask)
        if (strcmp(entry_name(st, beams, t->slot[s] - 1), name) == 0) return t->slot[s] - 1;
    return -1;
}

static void name_put(const tt_struct *st, tt_names *t, int beams, int i)
{
    unsigned long mask = (unsigned long)t->cap - 1, s = name_hash(entry_name(st, beams, i)) & mask;
    while (t->slot[s]) s = (s + 1) & mask;
    t->slot[s] = i + 1;
}

int tt_index_add_name(tt_struct *st, int beams, int i)
{
    tt_names *t = beams ? &st->beamnames : &st->nodenames;
    if (2 * (t->n + 1) > t->cap) {
        int cap = t->cap ? 2 * t->cap : 64;
        int *slot = calloc((size_t)cap, sizeof *slot);
        if (!slot) return -1;
        int *old = t->slot, oldcap = t->cap;
        t->slot = slot;
        t->cap = cap;
        for (int s = 0; s < oldcap; s++)
            if (old[s]) name_put(st, t, beams, old[s] - 1);
        free(old);
    }
    name_put(st, t, beams, i);
    t->n++;
    return 0;
}

int tt_index_named_node(const tt_struct *st, const char *name)
{
    return name_find(st, &st->nodenames, 0, name);
}

int tt_struct_find_beam(const tt_struct *st, const char *name)
{
    return name_find(st, &st->beamnames, 1, name);
}

void tt_index_free(tt_struct *st)
{
    free(st->ix.head);
    free(st->ix.next);
    free(st->nodenames.slot);
    free(st->beamnames.slot);
}
