#ifndef VAL_COMPARE_H
#define VAL_COMPARE_H

#include <stddef.h>

#include "sph_case.h"
#include "val_field.h"
#include "val_rows.h"
#include "val_series.h"

typedef struct {
    const sph_case *c;
    const char *kernel;
    long particles;
    const val_series *run;
    const val_series *gold;
    const val_series *matched;
    const char *matched_label;
    const val_series *paper;
    const char *paper_label;
    /* 1: the run comes from another code (sph_compare --grade, validate/sph-grade): kernel holds the
       code's name (no kernel check, no expected-fail), particles 0 means unknown (the generic
       thresholds), and the energy, hg and momentum rows come only where the run has their columns. */
    int grade;
    /* the field files of the run and of the gold (both or neither): the field rows, and their per-time
       norms into field_norms (gold_fields->ntimes of them, the caller's) */
    const val_field_file *run_fields, *gold_fields;
    val_field_norms *field_norms;
    /* the matched FEM run's field file, or NULL: the rows' matched columns (the run against it, it against
       the gold) */
    const val_field_file *matched_fields;
} val_compare_input;

#define VAL_COMPARE_MAX_ROWS 64

/* The gold reference's own errors: over the case's window t <= window (`# est_err_u_window`,
   `# est_err_sigma_window`, valid up to `# est_window_tmax`) and over the full run (`# est_err_u`,
   `# est_err_sigma`). Without a window (NaN) the windowed errors are the full ones. */
typedef struct {
    double window;
    double est_u, est_sigma;
    double est_u_full, est_sigma_full;
} val_compare_errors;

int val_compare_ref_errors(const val_series *gold, double *est_u, double *est_sigma);
int val_compare_gold_errors(const val_series *gold, const sph_case *c, val_compare_errors *ge);
int val_compare_rows(const val_compare_input *in, val_row *rows, size_t *n);
/* The oscillation rows of a case with [period] component (val_compare_period.c); none otherwise. */
int val_compare_period_rows(const val_compare_input *in, val_row *rows, size_t *n);
/* The field rows (val_compare_field.c) when the input has field files; none otherwise. */
int val_compare_field_rows(const val_compare_input *in, val_row *rows, size_t *n);
/* A new row of the comparison (case, particles, kernel, metric; no value, info). */
val_row *val_compare_row(const val_compare_input *in, val_row *rows, size_t *n, const char *metric);
/* The gold's '# key: x' as a non-negative number; NaN when absent. */
int val_compare_meta_number(const val_series *s, const char *key, double *x);
/* The same of a table's metadata. */
int val_compare_csv_number(const val_csv *t, const char *key, double *x);
/* An error when table t (NULL: none) states '# case:' other than name. */
int val_compare_case_check(const val_csv *t, const char *name);
size_t val_compare_count(const val_row *rows, size_t n, val_verdict v);

#endif
