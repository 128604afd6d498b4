#ifndef SPH_CSV_H
#define SPH_CSV_H

#include <stddef.h>

#include "sph_error.h"

/* A comma-separated table: "# key: value" metadata lines, one header row, data rows of
   text cells. Cells point into one buffer holding the file. */
typedef struct {
    const char *key;
    const char *value;
} sph_csv_meta;

typedef struct {
    char *path;
    char *buf;
    size_t nmeta;
    sph_csv_meta *meta;
    size_t ncols;
    char **names;
    int header_line;
    size_t nrows;
    char **cells;
    int *lines;
} sph_csv;

int sph_csv_read(const char *path, sph_csv **out, sph_error *err);
void sph_csv_free(sph_csv *t);
int sph_csv_column(const sph_csv *t, const char *name);
/* The indices of n required columns into c; SPH_ECOLUMN naming the file, line and first missing column. */
int sph_csv_columns(const sph_csv *t, const char *const *names, int n, int *c, sph_error *err);
/* sph_csv_read, then sph_csv_columns, then a zeroed array of nrows records of size elem (free it and
 * *t after use); on an error nothing is left allocated. */
int sph_csv_read_records(const char *path, const char *const *names, int n, int *c, size_t elem, sph_csv **t,
                         void **records, sph_error *err);
const char *sph_csv_meta_get(const sph_csv *t, const char *key);
const char *sph_csv_cell(const sph_csv *t, size_t row, size_t col);
/* A cell copied into dst (SPH_EFORMAT naming file, line and column if it does not fit). */
int sph_csv_cell_text(const sph_csv *t, size_t row, int col, char *dst, size_t cap, sph_error *err);
/* A cell as a number: NaN for an empty cell, SPH_EFORMAT naming file, line and column otherwise. */
int sph_csv_cell_number(const sph_csv *t, size_t row, int col, double *x, sph_error *err);

#endif
