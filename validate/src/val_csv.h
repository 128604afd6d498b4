#ifndef VAL_CSV_H
#define VAL_CSV_H

#include <stddef.h>
#include <stdio.h>

#include "sph_error.h"

/* A comma-separated table: "# key: value" metadata lines, one header row, data rows of
   text cells. Cells point into one buffer holding the file. */
typedef struct {
    const char *key;
    const char *value;
} val_csv_meta;

typedef struct {
    char *path;
    char *buf;
    size_t nmeta;
    val_csv_meta *meta;
    size_t ncols;
    char **names;
    int header_line;
    size_t nrows;
    char **cells;
    int *lines;
} val_csv;

int val_csv_read(const char *path, val_csv **out);
void val_csv_free(val_csv *t);
int val_csv_column(const val_csv *t, const char *name);
/* The indices of n required columns into c; SPH_ECOLUMN naming the file, line and first missing column. */
int val_csv_columns(const val_csv *t, const char *const *names, int n, int *c);
/* val_csv_read, then val_csv_columns, then a zeroed array of nrows records of size elem (free it and
 * *t after use); on an error nothing is left allocated. */
int val_csv_read_records(const char *path, const char *const *names, int n, int *c, size_t elem, val_csv **t,
                         void **records);
/* Writes ",x" (%.9e), or "," alone for NaN or an infinity: the number cell of the harness's CSV files. */
void val_csv_put_number(FILE *f, double x);
const char *val_csv_meta_get(const val_csv *t, const char *key);
const char *val_csv_cell(const val_csv *t, size_t row, size_t col);
/* A cell copied into dst (SPH_EFORMAT naming file, line and column if it does not fit). */
int val_csv_cell_text(const val_csv *t, size_t row, int col, char *dst, size_t cap);
/* A cell as a number: NaN for an empty cell, SPH_EFORMAT naming file, line and column otherwise. */
int val_csv_cell_number(const val_csv *t, size_t row, int col, double *x);

#endif
