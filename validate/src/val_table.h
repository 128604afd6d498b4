/* Convergence tables for papers (val_table): the ladder rows written by the harness, one CSV with the header
 *   case,method,resolution,h,metric,value,wall_s
 * (resolution: particles or P2 nodes, a positive integer; h > 0 the grid spacing; value the error, "nan" or
 * empty for a failed run; wall_s seconds, may be empty), in any order, into PREFIX.md, PREFIX.csv and
 * PREFIX.tex: one table per (case, metric), cases and metrics sorted by name, methods side by side sorted
 * by name, rows = the union of the methods' resolutions, ascending.
 *
 * PREFIX.csv is long format, after "# key: value" lines (title, input, generated, code_version), with
 * the header
 *   case,metric,method,kind,resolution,h,error,pair_order,pair_resolution,wall_s,slope,stderr,intercept,levels,expected_order
 * kind=level, one line per input row (case, metric, method, resolution):
 *   h, error (empty: the run failed, its value nan or missing), wall_s (empty: not recorded),
 *   pair_order = log(e_prev / error) / log(h_prev / h), where e_prev, h_prev are those of the level at
 *   pair_resolution: the next coarser resolution of that method with a finite error > 0 (both empty for the
 *   first such level, or when this level's error is not finite and > 0); slope..expected_order empty.
 * kind=fit, one line per (case, metric, method): resolution..wall_s empty; log(error) = intercept +
 *   slope log(h) (natural logarithms) by least squares over the method's levels with a finite error > 0
 *   (gsl_fit_linear, val_order_fit_levels); stderr the standard error of the slope (empty with fewer than
 *   3 levels), levels how many levels the fit used (slope and intercept empty with fewer than 2),
 *   expected_order the order given by --expected for that metric (empty if none).
 * Reals are written "%.9e". */
#ifndef VAL_TABLE_H
#define VAL_TABLE_H

#include <stddef.h>

#include "sph_error.h"
#include "val_order.h"

typedef struct {
    char case_name[64];
    char method[64];
    char metric[32];
    long resolution;
    double h;
    double value;         /* NaN: the run failed */
    double wall_s;        /* NaN: not recorded */
    int line;             /* line in the input file */
    double pair;          /* observed order against pair_resolution, NaN if none */
    long pair_resolution; /* 0: none */
} val_table_row;

/* The levels of one method in one (case, metric): rows[first .. first + n), resolution ascending. */
typedef struct {
    size_t first, n;
    val_order_fit fit; /* slope NaN: fewer than two finite levels */
} val_table_series;

/* One table: series[first .. first + n) share case and metric; res[0 .. nres) the union of their
   resolutions, ascending. */
typedef struct {
    size_t first, n;
    const long *res;
    size_t nres;
} val_table_group;

typedef struct {
    char *path;
    val_table_row *rows;
    size_t nrows;
    val_table_series *series;
    size_t nseries;
    val_table_group *groups;
    size_t ngroups;
    long *res;
} val_table;

#define VAL_TABLE_MAX_EXPECTED 32

/* --expected metric=order,...: the order a metric should converge at. */
typedef struct {
    size_t n;
    char metric[VAL_TABLE_MAX_EXPECTED][32];
    double order[VAL_TABLE_MAX_EXPECTED];
} val_table_expected;

/* What the headers of the outputs state. */
typedef struct {
    const char *title;
    const char *generated;
    const char *code_version;
    const val_table_expected *expected; /* may be NULL */
} val_table_info;

/* Reads and checks the rows (errors name the file and line), sorts them, computes the pair orders and the
   fits. */
int val_table_read(const char *path, val_table **out);
void val_table_free(val_table *t);

int val_table_expected_parse(const char *spec, val_table_expected *ex);
/* The expected order of a metric, NaN if none. */
double val_table_expected_get(const val_table_expected *ex, const char *metric);
int val_table_has_metric(const val_table *t, const char *metric);

/* PREFIX.md, PREFIX.csv, PREFIX.tex, each written as NAME.tmp, renamed once all three are complete. */
int val_table_write(const val_table *t, const char *prefix, const val_table_info *info);

#endif
