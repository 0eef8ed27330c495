/* The bulk data reader on memory buffers: field formats, continuations,
 * comments, typed values, the messages for bad input, INCLUDE, and the
 * time for a deck of 100,000 cards. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "io/bdf.h"
#include "tap.h"

static tt_bdf *read_text(const char *text, tt_err *err)
{
    tt_bdf *d = NULL;
    tt_bdf_read_buffer("deck.bdf", text, strlen(text), &d, err);
    return d;
}

static int field_is(const tt_bdf *d, int card, int k, const char *want)
{
    int nf;
    tt_bdf_card(d, card, NULL, NULL, &nf);
    const char *got = k <= nf ? tt_bdf_field(d, card, k, NULL) : "";
    if (strcmp(got, want) == 0) return 1;
    printf("# card %d field %d: got '%s', want '%s'\n", card, k, got, want);
    return 0;
}

static void formats(void)
{
    tt_err err;
    /* Columns: name 1-8, then fields of 8 (small) or 16 (large). */
    const char *text =
        "$ a comment line\n"
        "GRID           1              0.     1.5  -2.5E1\n"
        "grid,2,,1.0,2.0,3.0   $ free field, lower case, trailing comment\n"
        "GRID*                  3                             0.5            1.+2\n"
        "*                    7.0\n"
        "CBAR           1       1       1       2      0.      1.      0.        +C1\n"
        "+C1                          1.\n"
        "CBAR           2       1       2       3      0.      1.      0.\n"
        "                             2.\n"
        "SPC1,1,123,1,\n"
        ",4\n"
        "GRID\t5\t\t1.\n";
    tt_bdf *d = read_text(text, &err);
    if (!tap_ok(d != NULL, "a deck of every field format reads")) { printf("# %s\n", err.msg); return; }
    tap_ok(tt_bdf_ncards(d) == 7, "seven cards (got %d)", tt_bdf_ncards(d));
    int line;
    tap_ok(strcmp(tt_bdf_card(d, 0, NULL, &line, NULL), "GRID") == 0 && line == 2, "small field: name and line");
    tap_ok(field_is(d, 0, 3, "0.") && field_is(d, 0, 5, "-2.5E1"), "small field: fields 3 and 5");
    tap_ok(strcmp(tt_bdf_card(d, 1, NULL, NULL, NULL), "GRID") == 0 && field_is(d, 1, 5, "3.0"),
           "free field, upper-cased name");
    tap_ok(field_is(d, 2, 1, "3") && field_is(d, 2, 4, "1.+2") && field_is(d, 2, 5, "7.0"),
           "large field with a '*' continuation");
    tap_ok(field_is(d, 3, 11, "1."), "small field with a '+' continuation: field 11");
    tt_bdf_field(d, 3, 11, &line);
    tap_ok(line == 7, "a continued field knows its line (%d)", line);
    tap_ok(field_is(d, 4, 11, "2."), "implicit continuation (blank first field)");
    tap_ok(field_is(d, 5, 3, "1") && field_is(d, 5, 9, "4"), "free-field continuation after a short line");
    tap_ok(field_is(d, 6, 1, "5") && field_is(d, 6, 3, "1."), "tabs stop every 8 columns");
    tt_bdf_free(d);
}

static void values(void)
{
    long long i = 0;
    double x = 0;
    tap_ok(tt_bdf_value("", &i, &x) == TT_BDF_BLANK, "blank");
    tap_ok(tt_bdf_value("-12", &i, &x) == TT_BDF_INT && i == -12, "integer");
    tap_ok(tt_bdf_value("1.5+3", &i, &x) == TT_BDF_REAL && x == 1500.0, "1.5+3 is 1500");
    tap_ok(tt_bdf_value("2.D-1", &i, &x) == TT_BDF_REAL && x == 0.2, "2.D-1 is 0.2");
    tap_ok(tt_bdf_value(".5E1", &i, &x) == TT_BDF_REAL && x == 5.0, ".5E1 is 5");
    tap_ok(tt_bdf_value("7.", &i, &x) == TT_BDF_REAL && x == 7.0, "7. is a real");
    tap_ok(tt_bdf_value("1.2.3", &i, &x) == TT_BDF_STRING, "1.2.3 is not a number");
    tap_ok(tt_bdf_value("THRU", &i, &x) == TT_BDF_STRING, "THRU is a string");
    tap_ok(tt_bdf_value("1E", &i, &x) == TT_BDF_STRING, "1E is not a number");
}

static void expect_error(const char *text, const char *want, const char *name)
{
    tt_err err;
    tt_bdf *d = read_text(text, &err);
    int ok = d == NULL && strcmp(err.msg, want) == 0;
    tap_ok(ok, "%s", name);
    if (!ok) printf("# got: %s\n# want: %s\n", d ? "(no error)" : err.msg, want);
    tt_bdf_free(d);
}

static void errors(void)
{
    expect_error("GRID,1,,0.123456789,0.,0.\n",
                 "deck.bdf:1: GRID 1 field 3: '0.123456789' is wider than its 8 columns", "free field too wide");
    expect_error("GRID           1        0.12345678    0.\n",
                 "deck.bdf:1: GRID 1 field 4: '78    0.' has an embedded blank (a value wider than its 8 columns?)",
                 "fixed field spilling into the next");
    expect_error("$ nothing\n+C1     1\n", "deck.bdf:2: continuation line without a card",
                 "continuation without a card");
    expect_error("GR-ID   1\n", "deck.bdf:1: 'GR-ID' is not a card name", "bad card name");
    expect_error("GRID           1                                                                 X\n",
                 "deck.bdf:1: GRID: line wider than 80 columns", "fixed line wider than 80 columns");
    expect_error("INCLUDE 'no/such.bdf'\n",
                 "deck.bdf:1: INCLUDE: cannot read 'no/such.bdf': No such file or directory", "missing INCLUDE");
    expect_error("INCLUDE no.bdf\n", "deck.bdf:1: INCLUDE: the file name must be quoted", "unquoted INCLUDE");
}

static void include_and_control(void)
{
    char dir[] = "/tmp/ttail-bdf.XXXXXX";
    if (!mkdtemp(dir)) { tap_skip("no temporary directory", "INCLUDE"); return; }
    char main_path[64], sub_path[64];
    snprintf(main_path, sizeof main_path, "%s/main.bdf", dir);
    snprintf(sub_path, sizeof sub_path, "%s/sub.bdf", dir);
    FILE *f = fopen(sub_path, "w");
    fputs("GRID,2,,1.,0.,0.\nGRID,3\n", f);
    fclose(f);
    f = fopen(main_path, "w");
    fputs("SOL 145\nCEND\nSPC = 1\nBEGIN BULK\nGRID,1,,0.,0.,0.\nINCLUDE 'su\n b.bdf'\nGRID,4\nENDDATA\nGRID,5\n", f);
    fclose(f);
    tt_bdf *d;
    tt_err err;
    int rc = tt_bdf_read_file(main_path, &d, &err);
    if (!tap_ok(rc == 0, "a deck with case control and a split INCLUDE reads")) printf("# %s\n", err.msg);
    if (rc == 0) {
        int file, line;
        tap_ok(tt_bdf_ncards(d) == 4, "four cards: none after ENDDATA (got %d)", tt_bdf_ncards(d));
        tt_bdf_card(d, 2, &file, &line, NULL);
        tap_ok(strcmp(tt_bdf_file(d, file), sub_path) == 0 && line == 2,
               "the included card knows its file, relative to the including one, and line");
        tap_ok(tt_bdf_ncase(d) == 3 && strcmp(tt_bdf_case(d, 2, &line), "SPC = 1") == 0 && line == 3,
               "case control lines are kept");
        tt_bdf_free(d);
    }
    f = fopen(sub_path, "w");
    fputs("INCLUDE 'sub.bdf'\n", f);
    fclose(f);
    rc = tt_bdf_read_file(sub_path, &d, &err);
    tap_ok(rc == TT_EINVAL && strstr(err.msg, "INCLUDE 'sub.bdf': nested more than 16 deep (a cycle?)"),
           "an INCLUDE cycle is an error: %s", err.msg);
    remove(sub_path);
    remove(main_path);
    rmdir(dir);
}

static void speed(void)
{
    const int n = 100000;
    size_t cap = (size_t)n * 48, len = 0;
    char *buf = malloc(cap);
    for (int i = 1; i <= n; i++) {
        if (i % 2) len += (size_t)sprintf(buf + len, "GRID    %8d        %8.1f      0.      0.\n", i, 0.5 * i);
        else len += (size_t)sprintf(buf + len, "CONM2,%d,%d,,1.5\n", i, i - 1);
    }
    tt_bdf *d;
    tt_err err;
    clock_t t0 = clock();
    int rc = tt_bdf_read_buffer("big.bdf", buf, len, &d, &err);
    double t = (double)(clock() - t0) / CLOCKS_PER_SEC;
    tap_ok(rc == 0 && tt_bdf_ncards(d) == n, "100,000 cards read");
    tap_ok(t < 1.0, "in under 1 s (%.3f s)", t);
    if (rc == 0) tt_bdf_free(d);
    free(buf);
}

int main(void)
{
    formats();
    values();
    errors();
    include_and_control();
    speed();
    return tap_done();
}
