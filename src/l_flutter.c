/* Placeholder until this area lands. */
#include <lua.h>
#include "lbind.h"
void tt_l_flutter_open(lua_State *L, int mod) { (void)L; (void)mod; }
void tt_l_flutter_methods(lua_State *L) { (void)L; }
