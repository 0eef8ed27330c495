/* Shared by the flutter binding files (l_flutter.c, l_flutter_model.c). */
#ifndef TT_L_FLUTTER_H
#define TT_L_FLUTTER_H

#include <lua.h>
#include "flutter/flutter.h"

/* luaL_error with printf formats (%g). */
int tt_l_flutter_error(lua_State *L, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A list option ({v1, ...} or {from=, to=, step=|n=}, or one number) read
 * into a userdata buffer left on the stack; -1 when absent (nothing pushed). */
int tt_l_flutter_list(lua_State *L, int opt, const char *func, const char *key, double **out);
/* Density from rho= or altitude= (ISA), not both; rho is required when
 * def <= 0, else def is its default. */
double tt_l_flutter_density(lua_State *L, int opt, const char *func, double def);
/* Sort ascending and drop repeats; returns the new length. */
int tt_l_flutter_sortspeeds(double *v, int n);
/* The damping / damping_as options (values anchored in the registry). */
void tt_l_flutter_damping(lua_State *L, int opt, const char *func, tt_flutter_damping *d);
/* A Lua-owned slot for a Q table (freed by __gc), pushed on the stack. */
tt_qtab **tt_l_flutter_newtable(lua_State *L);
/* Apply the damping, solve with a progress bar on a terminal. Returns 0
 * with *out set, or 2 with nil, message pushed; raises on misuse. */
int tt_l_flutter_run(lua_State *L, const char *func, const tt_flutter_sys *sys,
                     const tt_flutter_opts *o, const tt_flutter_damping *d, int show_progress,
                     tt_flutter_result **out);
/* Registers m:flutter in the model method table on top of the stack. */
void tt_l_flutter_model_methods(lua_State *L);

#endif
