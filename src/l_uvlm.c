/* Placeholder until this area lands. */
#include <lua.h>
#include "lbind.h"
void tt_l_uvlm_methods(lua_State *L) { (void)L; }
