/* Placeholder until the aero area lands: no surfaces. */
#include <stdio.h>
#include <stdlib.h>
#include "aero.h"

struct tt_aero { int nsurf; };

tt_aero *tt_aero_alloc(void) { return calloc(1, sizeof(tt_aero)); }
void tt_aero_free(tt_aero *a) { free(a); }
void tt_aero_describe(const tt_aero *a, char *buf, size_t n) { snprintf(buf, n, "%d surfaces", a->nsurf); }
