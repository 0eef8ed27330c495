/* A watcher of the terminal for a long computation run from a full-screen
 * program (the explorer's s:busy): a thread polls stdin and the window
 * size and raises the interrupt flag (core/error.h) as soon as a key
 * arrives or the window is resized, so that the engine unwinds with
 * "interrupted" and the key waits to be read; meanwhile it writes a
 * spinner at a mark. The thread never calls curses (not thread-safe): the
 * mark is drawn with escape sequences prepared by the caller. */
#ifndef TT_WATCH_H
#define TT_WATCH_H

#include "core/error.h"

typedef struct tt_watch tt_watch;

/* Starts watching. pre moves the cursor to the mark (save, move), post
 * comes back (restore); empty strings draw nothing. The thread starts with
 * every signal blocked, so that SIGINT and SIGWINCH stay with the caller;
 * when no thread can be started nothing is watched and the call still
 * succeeds. TT_EIO when the watcher's pipe cannot be made. */
int tt_watch_start(tt_watch **out, const char *pre, const char *post, tt_err *err);
/* Stops the watcher and frees it; returns whether it raised the interrupt
 * (the flag is cleared again then). tt_watch_stop(NULL) returns 0. */
int tt_watch_stop(tt_watch *w);

/* The rows and columns of the terminal on stdout, 0 off one. */
void tt_watch_winsize(unsigned short *rows, unsigned short *cols);

#endif
