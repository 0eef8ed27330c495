/* The time-marching UVLM's binding (l_sim.c) and what it takes from the
 * linear UVLM's (l_uvlm.c). */
#ifndef TT_L_SIM_H
#define TT_L_SIM_H

#include <lua.h>
#include "uvlm/uvlm_model.h"

/* The UVLM options at idx read as m:flutter's (discrete convection by
 * default) and the model of stack index 1 built, its damping applied;
 * NULL with err set on failure (l_uvlm.c). */
tt_uvlm_model *tt_l_uvlm_build(lua_State *L, int idx, const char *func, tt_uvlm_opts *o, double *rho,
                               tt_err *err);

/* The option table's name of a lattice junction model (l_uvlm.c). */
const char *tt_l_uvlm_junction_name(tt_uvlm_junction j);

#endif
