/* ttail.matrix and ttail.cmatrix: Lua userdata owning a tt_mat / tt_cmat.
 *
 *   ttail.matrix(ROWS) | ttail.matrix(n [, m])      real; zero-filled n x m (m = n)
 *   ttail.cmatrix(ROWS) | ttail.cmatrix(n [, m])    complex; entries of ROWS are
 *   ttail.cmatrix(A)                                numbers or {re, im}; A real
 *   A.rows, A.cols, A:get(i, j), A:set(i, j, v [, im])   1-based
 *   A:copy(), A:t(), A:h() (conjugate transpose), A:re(), A:im(), A:norm()
 *   A:totable(), A:inv(), A:solve(B), A:eig([B] [, {vectors=, symmetric=, n=}])
 *   A + B, A - B, -A, A * B, x * A, A * x    (real and complex mix: complex)
 *
 * Eigenvalues come back as a Lua list: general problems give {re, im} pairs
 * in LAPACK's order (so they sort and index easily in Lua, and pair with the
 * columns of the cmatrix V returned when vectors = true, unit 2-norm); with a
 * B they solve A v = lambda B v, an infinite lambda (beta = 0) being
 * {math.huge, 0}. symmetric = true solves the real symmetric problem
 * A v = w B v (B positive definite, identity when absent) for the lowest n
 * values as plain numbers, ascending, with B-normalised real vectors.
 *
 * Every temporary is itself a userdata, so an error raised half-way never
 * leaks. Numerical failures (singular, no convergence) return
 * nil, message; misuse raises. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <lua.h>
#include <lauxlib.h>
#include "lbind.h"
#include "core/linalg.h"
#include "lutil.h"

typedef struct { tt_mat *m; } mat_ud;
typedef struct { tt_cmat *m; } cmat_ud;

tt_mat *tt_l_checkmatrix(lua_State *L, int idx)
{
    mat_ud *u = luaL_checkudata(L, idx, TT_MATRIX_MT);
    if (!u->m) tt_l_closed(L, "A", TT_MATRIX_MT);
    return u->m;
}

tt_cmat *tt_l_checkcmatrix(lua_State *L, int idx)
{
    cmat_ud *u = luaL_checkudata(L, idx, TT_CMATRIX_MT);
    if (!u->m) tt_l_closed(L, "A", TT_CMATRIX_MT);
    return u->m;
}

void tt_l_pushmatrix(lua_State *L, tt_mat *A)
{
    mat_ud *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->m = A;
    luaL_setmetatable(L, TT_MATRIX_MT);
}

void tt_l_pushcmatrix(lua_State *L, tt_cmat *A)
{
    cmat_ud *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->m = A;
    luaL_setmetatable(L, TT_CMATRIX_MT);
}

/* New userdata on the stack, made valid (closed) before the allocation so a
 * failure leaves nothing to leak. */
static tt_mat *newmat(lua_State *L, int rows, int cols)
{
    tt_l_pushmatrix(L, NULL);
    mat_ud *u = lua_touserdata(L, -1);
    u->m = tt_mat_alloc(rows, cols);
    if (!u->m) luaL_error(L, "ttail.matrix: out of memory for a %dx%d matrix", rows, cols);
    return u->m;
}

static tt_cmat *newcmat(lua_State *L, int rows, int cols)
{
    tt_l_pushcmatrix(L, NULL);
    cmat_ud *u = lua_touserdata(L, -1);
    u->m = tt_cmat_alloc(rows, cols);
    if (!u->m) luaL_error(L, "ttail.cmatrix: out of memory for a %dx%d matrix", rows, cols);
    return u->m;
}

static tt_cmat *tocomplex(lua_State *L, const tt_mat *A)
{
    tt_cmat *C = newcmat(L, A->rows, A->cols);
    for (size_t k = 0; k < (size_t)A->rows * A->cols; k++) C->a[k] = A->a[k];
    return C;
}

enum { K_OTHER, K_NUM, K_REAL, K_CPLX };

/* Type names for messages: the metatable name for userdata that have one. */
static const char *tname(lua_State *L, int idx)
{
    int t = luaL_getmetafield(L, idx, "__name");
    const char *s = t == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, idx);
    if (t != LUA_TNIL) lua_pop(L, 1);   /* the name stays anchored in the metatable */
    return s;
}

/* What the value at idx is: a number, a real or a complex matrix. */
static int operand(lua_State *L, int idx, tt_mat **r, tt_cmat **c)
{
    if (lua_type(L, idx) == LUA_TNUMBER) return K_NUM;
    mat_ud *u = luaL_testudata(L, idx, TT_MATRIX_MT);
    if (u) {
        if (!u->m) tt_l_closed(L, "A", TT_MATRIX_MT);
        *r = u->m;
        return K_REAL;
    }
    cmat_ud *v = luaL_testudata(L, idx, TT_CMATRIX_MT);
    if (v) {
        if (!v->m) tt_l_closed(L, "A", TT_CMATRIX_MT);
        *c = v->m;
        return K_CPLX;
    }
    return K_OTHER;
}

static int checkdim(lua_State *L, int idx, const char *who)
{
    lua_Integer n = luaL_checkinteger(L, idx);
    if (n < 0 || n > 1000000) luaL_error(L, "%s: dimension %I out of range", who, n);
    return (int)n;
}

/* ---- constructors ---- */

/* Reader NAME of lua/ttail/matrix.lua on ROWS (argument 1) and who, with
 * more arguments above; its results stay on the stack. */
static void rows_reader(lua_State *L, const char *name, const char *who, int nmore, int nres)
{
    tt_l_require(L, "ttail.matrix");
    lua_getfield(L, -1, name);
    lua_remove(L, -2);
    lua_pushvalue(L, 1);
    lua_pushstring(L, who);
    lua_rotate(L, -3 - nmore, 3);
    lua_call(L, 2 + nmore, nres);
}

/* The matrix of the table of rows at 1, complex or real, on the stack:
 * its shape checked, then allocated, then its entries read (lua/ttail). */
static void from_rows(lua_State *L, const char *who, int cplx)
{
    luaL_argexpected(L, lua_istable(L, 1), 1,
                     cplx ? "table of rows, dimensions or ttail.matrix" : "table of rows or dimensions");
    rows_reader(L, "shape", who, 0, 2);
    int r = (int)lua_tointeger(L, -2), c = (int)lua_tointeger(L, -1);
    lua_pop(L, 2);
    tt_mat *A = cplx ? NULL : newmat(L, r, c);
    tt_cmat *Z = cplx ? newcmat(L, r, c) : NULL;
    lua_pushinteger(L, r);
    lua_pushinteger(L, c);
    lua_pushboolean(L, cplx);
    rows_reader(L, "entries", who, 3, 1);
    for (int i = 0; i < r; i++)
        for (int j = 0; j < c; j++) {
            size_t e = (size_t)i * c + j;
            if (cplx) {
                lua_rawgeti(L, -1, (lua_Integer)(2 * e + 1));
                lua_rawgeti(L, -2, (lua_Integer)(2 * e + 2));
                double re = lua_tonumber(L, -2);
                TT_AT(Z, i, j) = lua_isboolean(L, -1) ? re : re + I * lua_tonumber(L, -1);
                lua_pop(L, 2);
            } else {
                lua_rawgeti(L, -1, (lua_Integer)(e + 1));
                TT_AT(A, i, j) = lua_tonumber(L, -1);
                lua_pop(L, 1);
            }
        }
    lua_pop(L, 1);
}

static int matrix_new(lua_State *L)
{
    const char *who = "ttail.matrix";
    if (lua_type(L, 1) == LUA_TNUMBER) {
        int r = checkdim(L, 1, who), c = lua_isnoneornil(L, 2) ? r : checkdim(L, 2, who);
        newmat(L, r, c);
        return 1;
    }
    from_rows(L, who, 0);
    return 1;
}

static int cmatrix_new(lua_State *L)
{
    const char *who = "ttail.cmatrix";
    if (lua_type(L, 1) == LUA_TNUMBER) {
        int r = checkdim(L, 1, who), c = lua_isnoneornil(L, 2) ? r : checkdim(L, 2, who);
        newcmat(L, r, c);
        return 1;
    }
    if (luaL_testudata(L, 1, TT_MATRIX_MT)) {
        tocomplex(L, tt_l_checkmatrix(L, 1));
        return 1;
    }
    from_rows(L, who, 1);
    return 1;
}

/* ---- metamethods ---- */

static int matrix_gc(lua_State *L)
{
    mat_ud *u = luaL_checkudata(L, 1, TT_MATRIX_MT);
    tt_mat_free(u->m);
    u->m = NULL;
    return 0;
}

static int cmatrix_gc(lua_State *L)
{
    cmat_ud *u = luaL_checkudata(L, 1, TT_CMATRIX_MT);
    tt_cmat_free(u->m);
    u->m = NULL;
    return 0;
}

/* A.rows, A.cols, then the methods (upvalue 1). A closed matrix still
 * finds its methods, so that A:get(1, 1) says which call met the closed
 * matrix; its sizes are gone (dims NULL). */
static int index_common(lua_State *L, const int *dims, const char *closed)
{
    const char *k = lua_tostring(L, 2);
    int size = k && (strcmp(k, "rows") == 0 || strcmp(k, "cols") == 0);
    if (size && !dims) luaL_argerror(L, 1, closed);
    if (size) { lua_pushinteger(L, dims[k[0] == 'c']); return 1; }
    lua_pushvalue(L, 2);
    lua_rawget(L, lua_upvalueindex(1));
    return 1;
}

static int matrix_index(lua_State *L)
{
    mat_ud *u = luaL_checkudata(L, 1, TT_MATRIX_MT);
    int dims[2] = { u->m ? u->m->rows : 0, u->m ? u->m->cols : 0 };
    return index_common(L, u->m ? dims : NULL, "the ttail.matrix is closed");
}

static int cmatrix_index(lua_State *L)
{
    cmat_ud *u = luaL_checkudata(L, 1, TT_CMATRIX_MT);
    int dims[2] = { u->m ? u->m->rows : 0, u->m ? u->m->cols : 0 };
    return index_common(L, u->m ? dims : NULL, "the ttail.cmatrix is closed");
}

static const char *const opname[] = { ['+'] = "add", ['-'] = "subtract", ['*'] = "multiply" };

static int arith(lua_State *L, int op)
{
    tt_mat *ra = NULL, *rb = NULL;
    tt_cmat *ca = NULL, *cb = NULL;
    int ka = operand(L, 1, &ra, &ca), kb = operand(L, 2, &rb, &cb);
    /* Two numbers reach here only when a metamethod is called directly. */
    if (ka == K_OTHER || kb == K_OTHER || (ka == K_NUM && kb == K_NUM) ||
        (op != '*' && (ka == K_NUM || kb == K_NUM)))
        return luaL_error(L, "ttail.matrix: cannot %s a %s and a %s", opname[op],
                          tname(L, 1), tname(L, 2));
    if (ka == K_NUM || kb == K_NUM) {
        double s = lua_tonumber(L, ka == K_NUM ? 1 : 2);
        int k = ka == K_NUM ? kb : ka;
        if (k == K_REAL) {
            tt_mat *X = ra ? ra : rb, *Y = newmat(L, X->rows, X->cols);
            for (size_t e = 0; e < (size_t)X->rows * X->cols; e++) Y->a[e] = s * X->a[e];
        } else {
            tt_cmat *X = ca ? ca : cb, *Y = newcmat(L, X->rows, X->cols);
            for (size_t e = 0; e < (size_t)X->rows * X->cols; e++) Y->a[e] = s * X->a[e];
        }
        return 1;
    }
    int ar = ra ? ra->rows : ca->rows, ac = ra ? ra->cols : ca->cols;
    int br = rb ? rb->rows : cb->rows, bc = rb ? rb->cols : cb->cols;
    if (op == '*' ? ac != br : (ar != br || ac != bc))
        return luaL_error(L, "ttail.matrix: cannot %s a %dx%d and a %dx%d matrix", opname[op], ar, ac, br, bc);
    if (ka == K_REAL && kb == K_REAL) {
        if (op == '*') {
            tt_mat *Y = newmat(L, ar, bc);
            tt_linalg_gemm('N', 'N', 1.0, ra, rb, 0.0, Y);
        } else {
            tt_mat *Y = newmat(L, ar, ac);
            double s = op == '+' ? 1 : -1;
            for (size_t e = 0; e < (size_t)ar * ac; e++) Y->a[e] = ra->a[e] + s * rb->a[e];
        }
        return 1;
    }
    if (ka == K_REAL) ca = tocomplex(L, ra);
    if (kb == K_REAL) cb = tocomplex(L, rb);
    if (op == '*') {
        tt_cmat *Y = newcmat(L, ar, bc);
        tt_linalg_zgemm('N', 'N', 1.0, ca, cb, 0.0, Y);
    } else {
        tt_cmat *Y = newcmat(L, ar, ac);
        double s = op == '+' ? 1 : -1;
        for (size_t e = 0; e < (size_t)ar * ac; e++) Y->a[e] = ca->a[e] + s * cb->a[e];
    }
    return 1;
}

static int m_add(lua_State *L) { return arith(L, '+'); }
static int m_sub(lua_State *L) { return arith(L, '-'); }
static int m_mul(lua_State *L) { return arith(L, '*'); }

static int m_unm(lua_State *L)
{
    lua_settop(L, 1);
    lua_pushnumber(L, -1);
    return arith(L, '*');
}

/* ---- element access ---- */

static void checkindex(lua_State *L, const char *who, int rows, int cols, int *i, int *j)
{
    lua_Integer a = luaL_checkinteger(L, 2), b = luaL_checkinteger(L, 3);
    if (a < 1 || a > rows || b < 1 || b > cols)
        luaL_error(L, "%s: index (%I, %I) out of range for %dx%d matrix", who, a, b, rows, cols);
    *i = (int)a - 1;
    *j = (int)b - 1;
}

static int matrix_get(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1);
    int i, j;
    checkindex(L, "ttail.matrix:get", A->rows, A->cols, &i, &j);
    lua_pushnumber(L, TT_AT(A, i, j));
    return 1;
}

static int matrix_set(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1);
    int i, j;
    checkindex(L, "ttail.matrix:set", A->rows, A->cols, &i, &j);
    TT_AT(A, i, j) = luaL_checknumber(L, 4);
    return 0;
}

static int cmatrix_get(lua_State *L)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1);
    int i, j;
    checkindex(L, "ttail.cmatrix:get", A->rows, A->cols, &i, &j);
    lua_pushnumber(L, creal(TT_AT(A, i, j)));
    lua_pushnumber(L, cimag(TT_AT(A, i, j)));
    return 2;
}

static int cmatrix_set(lua_State *L)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1);
    int i, j;
    checkindex(L, "ttail.cmatrix:set", A->rows, A->cols, &i, &j);
    double re = luaL_checknumber(L, 4), im = luaL_optnumber(L, 5, 0);
    TT_AT(A, i, j) = re + I * im;
    return 0;
}

static int matrix_totable(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1);
    lua_createtable(L, A->rows, 0);
    for (int i = 0; i < A->rows; i++) {
        lua_createtable(L, A->cols, 0);
        for (int j = 0; j < A->cols; j++) {
            lua_pushnumber(L, TT_AT(A, i, j));
            lua_rawseti(L, -2, j + 1);
        }
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

static void pushpair(lua_State *L, double complex z)
{
    lua_createtable(L, 2, 0);
    lua_pushnumber(L, creal(z));
    lua_rawseti(L, -2, 1);
    lua_pushnumber(L, cimag(z));
    lua_rawseti(L, -2, 2);
}

static int cmatrix_totable(lua_State *L)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1);
    lua_createtable(L, A->rows, 0);
    for (int i = 0; i < A->rows; i++) {
        lua_createtable(L, A->cols, 0);
        for (int j = 0; j < A->cols; j++) {
            pushpair(L, TT_AT(A, i, j));
            lua_rawseti(L, -2, j + 1);
        }
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

/* ---- whole-matrix methods ---- */

static int matrix_copy(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1), *B = newmat(L, A->rows, A->cols);
    memcpy(B->a, A->a, (size_t)A->rows * A->cols * sizeof *B->a);
    return 1;
}

static int cmatrix_copy(lua_State *L)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1), *B = newcmat(L, A->rows, A->cols);
    memcpy(B->a, A->a, (size_t)A->rows * A->cols * sizeof *B->a);
    return 1;
}

static int matrix_t(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1), *B = newmat(L, A->cols, A->rows);
    for (int j = 0; j < A->cols; j++)
        for (int i = 0; i < A->rows; i++) TT_AT(B, j, i) = TT_AT(A, i, j);
    return 1;
}

static int ctranspose(lua_State *L, int conjugate)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1), *B = newcmat(L, A->cols, A->rows);
    for (int j = 0; j < A->cols; j++)
        for (int i = 0; i < A->rows; i++)
            TT_AT(B, j, i) = conjugate ? conj(TT_AT(A, i, j)) : TT_AT(A, i, j);
    return 1;
}

static int cmatrix_t(lua_State *L) { return ctranspose(L, 0); }
static int cmatrix_h(lua_State *L) { return ctranspose(L, 1); }

static int cmatrix_part(lua_State *L, int imag)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1);
    tt_mat *B = newmat(L, A->rows, A->cols);
    for (size_t e = 0; e < (size_t)A->rows * A->cols; e++) B->a[e] = imag ? cimag(A->a[e]) : creal(A->a[e]);
    return 1;
}

static int cmatrix_re(lua_State *L) { return cmatrix_part(L, 0); }
static int cmatrix_im(lua_State *L) { return cmatrix_part(L, 1); }

static int matrix_re(lua_State *L) { return matrix_copy(L); }

static int matrix_im(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1);
    newmat(L, A->rows, A->cols);
    return 1;
}

static int matrix_norm(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1);
    double s = 0;
    for (size_t e = 0; e < (size_t)A->rows * A->cols; e++) s += A->a[e] * A->a[e];
    lua_pushnumber(L, sqrt(s));
    return 1;
}

static int cmatrix_norm(lua_State *L)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1);
    double s = 0;
    for (size_t e = 0; e < (size_t)A->rows * A->cols; e++)
        s += creal(A->a[e]) * creal(A->a[e]) + cimag(A->a[e]) * cimag(A->a[e]);
    lua_pushnumber(L, sqrt(s));
    return 1;
}

static int matrix_inv(lua_State *L)
{
    tt_mat *A = tt_l_checkmatrix(L, 1), *B = newmat(L, A->rows, A->cols);
    tt_err err;
    memcpy(B->a, A->a, (size_t)A->rows * A->cols * sizeof *B->a);
    if (tt_linalg_inv(B, &err)) return tt_l_fail(L, "ttail.matrix", &err);
    return 1;
}

static int cmatrix_inv(lua_State *L)
{
    tt_cmat *A = tt_l_checkcmatrix(L, 1), *B = newcmat(L, A->rows, A->cols);
    tt_err err;
    memcpy(B->a, A->a, (size_t)A->rows * A->cols * sizeof *B->a);
    if (tt_linalg_cinv(B, &err)) return tt_l_fail(L, "ttail.cmatrix", &err);
    return 1;
}

/* X = A \ B; complex when either is. */
static int m_solve(lua_State *L)
{
    tt_mat *ra = NULL, *rb = NULL;
    tt_cmat *ca = NULL, *cb = NULL;
    int ka = operand(L, 1, &ra, &ca), kb = operand(L, 2, &rb, &cb);
    const char *who = ka == K_CPLX ? "ttail.cmatrix" : "ttail.matrix";
    if (ka != K_REAL && ka != K_CPLX) return luaL_typeerror(L, 1, "ttail.matrix");
    if (kb != K_REAL && kb != K_CPLX) return luaL_typeerror(L, 2, "ttail.matrix or ttail.cmatrix");
    tt_err err;
    if (ka == K_REAL && kb == K_REAL) {
        tt_mat *LU = newmat(L, ra->rows, ra->cols), *X = newmat(L, rb->rows, rb->cols);
        memcpy(LU->a, ra->a, (size_t)ra->rows * ra->cols * sizeof *LU->a);
        memcpy(X->a, rb->a, (size_t)rb->rows * rb->cols * sizeof *X->a);
        if (tt_linalg_solve(LU, X, &err)) return tt_l_fail(L, who, &err);
        return 1;
    }
    tt_cmat *LU = ka == K_REAL ? tocomplex(L, ra) : NULL;
    if (!LU) {
        LU = newcmat(L, ca->rows, ca->cols);
        memcpy(LU->a, ca->a, (size_t)ca->rows * ca->cols * sizeof *LU->a);
    }
    tt_cmat *X = kb == K_REAL ? tocomplex(L, rb) : NULL;
    if (!X) {
        X = newcmat(L, cb->rows, cb->cols);
        memcpy(X->a, cb->a, (size_t)cb->rows * cb->cols * sizeof *X->a);
    }
    if (tt_linalg_csolve(LU, X, &err)) return tt_l_fail(L, who, &err);
    return 1;
}

/* A:eig([B] [, opts]): see the comment at the top of the file. The options
 * are read before the matrices are taken: an option table's metamethods
 * can close A or B. */
static int m_eig(lua_State *L)
{
    static const char *const known[] = { "vectors", "symmetric", "n", NULL };
    tt_mat *ra = NULL, *rb = NULL;
    tt_cmat *ca = NULL, *cb = NULL;
    int ka = operand(L, 1, &ra, &ca), kb = K_OTHER, optidx = 0;
    const char *who = ka == K_CPLX ? "ttail.cmatrix:eig" : "ttail.matrix:eig";
    if (ka != K_REAL && ka != K_CPLX) return luaL_typeerror(L, 1, "ttail.matrix");
    int hasb = !lua_isnoneornil(L, 2) && !lua_istable(L, 2);
    optidx = hasb ? (lua_istable(L, 3) ? 3 : 0) : lua_istable(L, 2) ? 2 : 0;
    int vectors = 0, symmetric = 0, n = 0;
    if (optidx) {
        tt_l_checkopts(L, optidx, who, known, 0);
        vectors = tt_l_optbool(L, optidx, who, "vectors", 0);
        symmetric = tt_l_optbool(L, optidx, who, "symmetric", 0);
        n = tt_l_optint(L, optidx, who, "n", 0);
    }
    ka = operand(L, 1, &ra, &ca);
    if (hasb) {
        kb = operand(L, 2, &rb, &cb);
        if (kb != K_REAL && kb != K_CPLX) return luaL_typeerror(L, 2, "matrix B or option table");
    }
    int N = ra ? ra->rows : ca->rows;
    if ((ra ? ra->cols : ca->cols) != N)
        return luaL_error(L, "%s: matrix is %dx%d, not square", who, N, ra ? ra->cols : ca->cols);
    if (kb != K_OTHER && ((rb ? rb->rows : cb->rows) != N || (rb ? rb->cols : cb->cols) != N))
        return luaL_error(L, "%s: B is %dx%d, A is %dx%d", who, rb ? rb->rows : cb->rows,
                          rb ? rb->cols : cb->cols, N, N);
    if (!symmetric && n) return luaL_error(L, "%s: option 'n' needs symmetric = true", who);
    tt_err err;

    if (symmetric) {
        if (ka != K_REAL || kb == K_CPLX)
            return luaL_error(L, "%s: symmetric = true needs real matrices", who);
        if (!n) n = N;
        if (n < 1 || n > N) return luaL_error(L, "%s: option 'n' must be in 1..%d (got %d)", who, N, n);
        if (!rb) {
            rb = newmat(L, N, N);
            for (int i = 0; i < N; i++) TT_AT(rb, i, i) = 1;
        }
        tt_mat *w = newmat(L, n, 1), *V = newmat(L, N, n);
        int vidx = lua_gettop(L);
        if (tt_linalg_sygv_lowest(ra, rb, n, w->a, V, &err)) return tt_l_fail(L, who, &err);
        lua_createtable(L, n, 0);
        for (int j = 0; j < n; j++) {
            lua_pushnumber(L, w->a[j]);
            lua_rawseti(L, -2, j + 1);
        }
        if (!vectors) return 1;
        lua_pushvalue(L, vidx);
        return 2;
    }

    tt_cmat *V = NULL, *W;
    int vidx = 0;
    if (vectors) {
        V = newcmat(L, N, N);
        vidx = lua_gettop(L);
    }
    if (kb == K_OTHER) {
        W = newcmat(L, N, 1);
        int rc = ka == K_REAL ? tt_linalg_eig(ra, W->a, V, &err) : tt_linalg_ceig(ca, W->a, V, &err);
        if (rc) return tt_l_fail(L, who, &err);
    } else {
        if (ka == K_REAL) ca = tocomplex(L, ra);
        if (kb == K_REAL) cb = tocomplex(L, rb);
        tt_cmat *AB = newcmat(L, N, 2);
        W = AB;
        if (tt_linalg_cggev(ca, cb, AB->a, AB->a + N, V, &err)) return tt_l_fail(L, who, &err);
        for (int j = 0; j < N; j++) {
            double complex al = AB->a[j], be = AB->a[N + j];
            W->a[j] = be != 0 ? al / be : al != 0 ? HUGE_VAL : NAN;
        }
    }
    lua_createtable(L, N, 0);
    for (int j = 0; j < N; j++) {
        pushpair(L, W->a[j]);
        lua_rawseti(L, -2, j + 1);
    }
    if (!vectors) return 1;
    lua_pushvalue(L, vidx);
    return 2;
}

void tt_l_matrix_open(lua_State *L, int mod)
{
    static const luaL_Reg rmeta[] = {
        { "__gc", matrix_gc }, { "__index", matrix_index },
        { "__add", m_add }, { "__sub", m_sub }, { "__mul", m_mul }, { "__unm", m_unm },
        { NULL, NULL } };
    static const luaL_Reg rmethods[] = {
        { "get", matrix_get }, { "set", matrix_set }, { "copy", matrix_copy }, { "t", matrix_t },
        { "h", matrix_t }, { "re", matrix_re }, { "im", matrix_im }, { "norm", matrix_norm },
        { "totable", matrix_totable }, { "inv", matrix_inv }, { "solve", m_solve }, { "eig", m_eig },
        { NULL, NULL } };
    static const luaL_Reg cmeta[] = {
        { "__gc", cmatrix_gc }, { "__index", cmatrix_index },
        { "__add", m_add }, { "__sub", m_sub }, { "__mul", m_mul }, { "__unm", m_unm },
        { NULL, NULL } };
    static const luaL_Reg cmethods[] = {
        { "get", cmatrix_get }, { "set", cmatrix_set }, { "copy", cmatrix_copy }, { "t", cmatrix_t },
        { "h", cmatrix_h }, { "re", cmatrix_re }, { "im", cmatrix_im }, { "norm", cmatrix_norm },
        { "totable", cmatrix_totable }, { "inv", cmatrix_inv }, { "solve", m_solve }, { "eig", m_eig },
        { NULL, NULL } };

    /* __tostring is Lua policy (lua/ttail/matrix.lua) */
    tt_l_require(L, "ttail.matrix");
    lua_getfield(L, -1, "attach");
    tt_l_newclass(L, TT_MATRIX_MT, rmeta, rmethods);
    tt_l_newclass(L, TT_CMATRIX_MT, cmeta, cmethods);
    lua_call(L, 2, 0);
    lua_pop(L, 1);

    lua_pushcfunction(L, matrix_new);
    lua_setfield(L, mod, "matrix");
    lua_pushcfunction(L, cmatrix_new);
    lua_setfield(L, mod, "cmatrix");
}
