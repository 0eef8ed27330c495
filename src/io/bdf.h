/* Nastran bulk data: a deck read into cards of text fields, each field with
 * the file and line it came from. This is the mechanism only (the format);
 * what the cards mean to ttail is Lua policy (lua/ttail/bdf.lua).
 *
 * The format: small (8-column) and large (16-column, name ending in '*')
 * fixed fields, free fields (commas), continuation lines (a first field
 * that is blank or starts with '+' or '*'), INCLUDE relative to the
 * including file, '$' comments, executive and case control before
 * BEGIN BULK (kept as lines), ENDDATA. Data fields are numbered from 1
 * after the card name, eight per logical line, continuation markers left
 * out: field k is Nastran field (k-1)%8+2 of line (k-1)/8+1. */
#ifndef TT_BDF_H
#define TT_BDF_H

#include <stddef.h>
#include "core/error.h"

typedef struct tt_bdf tt_bdf;

/* Read a deck from a file, or from a memory buffer named `name` (INCLUDE
 * paths are relative to the directory of `name`). Bad input gives TT_EINVAL
 * with "FILE:LINE: CARD field K: why"; an unreadable file TT_EIO. Nothing
 * is returned on failure. */
int tt_bdf_read_file(const char *path, tt_bdf **out, tt_err *err);
int tt_bdf_read_buffer(const char *name, const char *buf, size_t len, tt_bdf **out, tt_err *err);
void tt_bdf_free(tt_bdf *d);

int tt_bdf_ncards(const tt_bdf *d);
/* Card i (0-based): its upper-case name (without '*'), its file index, the
 * line it starts on and its number of data fields. */
const char *tt_bdf_card(const tt_bdf *d, int i, int *file, int *line, int *nfields);
/* Data field k (1-based) of card i: trimmed text ("" when blank) and line. */
const char *tt_bdf_field(const tt_bdf *d, int i, int k, int *line);
int tt_bdf_nfiles(const tt_bdf *d);
const char *tt_bdf_file(const tt_bdf *d, int file);
/* Executive and case control lines (before BEGIN BULK), comments removed. */
int tt_bdf_ncase(const tt_bdf *d);
const char *tt_bdf_case(const tt_bdf *d, int i, int *line);

/* The type of a field's text: blank, an integer, a real (Nastran forms
 * such as 1.5, 1.5E3, 1.5+3, 1.5D-3, 7.) or anything else (a string). */
enum { TT_BDF_BLANK = 0, TT_BDF_INT, TT_BDF_REAL, TT_BDF_STRING };
int tt_bdf_value(const char *text, long long *i, double *x);

#endif
