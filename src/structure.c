/* Placeholder until the structure area lands: an empty structure. */
#include <stdio.h>
#include <stdlib.h>
#include "structure.h"

struct tt_struct { int nnodes; };

tt_struct *tt_struct_alloc(void) { return calloc(1, sizeof(tt_struct)); }
void tt_struct_free(tt_struct *st) { free(st); }
void tt_struct_describe(const tt_struct *st, char *buf, size_t n) { snprintf(buf, n, "%d nodes", st->nnodes); }
