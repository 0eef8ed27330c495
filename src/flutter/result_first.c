/* What a flutter result reports of its points (flutter.h). */
#include "flutter.h"

const tt_flutter_point *tt_flutter_result_first(const tt_flutter_result *r)
{
    const tt_flutter_point *best = NULL;
    for (int i = 0; i < r->npoints; i++) {
        const tt_flutter_point *p = &r->points[i];
        if (p->kind == TT_POINT_FLUTTER && !p->restabilising && !p->unresolved
            && (!best || p->speed < best->speed))
            best = p;
    }
    return best;
}

const char *tt_flutter_unresolved_name(int unresolved)
{
    if (!unresolved) return NULL;
    if (unresolved == (TT_UNRESOLVED_MESH | TT_UNRESOLVED_TABLE)) return "mesh and table";
    return unresolved == TT_UNRESOLVED_MESH ? "mesh" : "table";
}
