/* Running Lua chunks for the program: protected calls that Ctrl-C can
 * interrupt, error reports in the "ttail: FILE:LINE: message" format, and
 * the interactive read-eval-print loop. */
#ifndef TT_REPL_H
#define TT_REPL_H

#include <lua.h>

extern const char *tt_progname;

/* Call the function below narg arguments with a traceback handler (when
 * traceback is set) while SIGINT interrupts it; returns the lua_pcall
 * status. */
int tt_repl_docall(lua_State *L, int narg, int nres, int traceback);

/* Print the error on top of the stack to stderr and pop it when status is
 * not LUA_OK; returns status. */
int tt_repl_report(lua_State *L, int status);

/* The REPL on stdin. With `terminal` set: prompts, line editing, history
 * and Ctrl-C at the prompt; otherwise lines are read silently. Returns the
 * exit status: 0, or 1 when a chunk failed and stdin is not a terminal. */
int tt_repl_run(lua_State *L, int terminal);

#endif
