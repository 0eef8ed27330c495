/* Placeholder until this area lands. */
#include <lua.h>
#include "lbind.h"
void tt_l_plot_open(lua_State *L, int mod) { (void)L; (void)mod; }
