#ifndef TT_PROGRESS_H
#define TT_PROGRESS_H

/* Progress of a long engine loop. The engine only reports (stage, done of
 * total); whoever called it decides whether and how to show it (the Lua
 * binding draws a bar on a terminal). A zeroed struct reports nothing. */
typedef struct tt_progress {
    void (*fn)(void *ctx, const char *stage, int done, int total);
    void *ctx;
} tt_progress;

static inline void tt_progress_report(const tt_progress *p, const char *stage, int done, int total)
{
    if (p && p->fn) p->fn(p->ctx, stage, done, total);
}

#endif
