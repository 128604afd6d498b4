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
/* Writes ",x" (%.9e), or "," alone for NaN or an infinity: the number cell of the harness's CSV files. */
void val_csv_put_number(FILE *f, double x);
const char *val_csv_meta_get(const val_csv *t, const char *key);
const char *val_csv_cell(const val_csv *t, size_t row, size_t col);
/* A cell copied into dst (SPH_EFORMAT naming file, line and column if it does not fit). */
int val_csv_cell_text(const val_csv *t, size_t row, int col, char *dst, size_t cap);
/* A cell as a number: NaN for an empty cell, SPH_EFORMAT naming file, line and column otherwise. */
int val_csv_cell_number(const val_csv *t, size_t row, int col, double *x);

/* Records in named CSV columns (the comparison rows, the variant rows): each field a column of one type,
   text (char[size]; commas written as ';', line breaks as ' '), a whole number (long; an empty cell reads
   0), a real (double; empty: NaN, written by val_csv_put_number) or one of the NULL-terminated names (an
   enum stored as int). */
typedef enum { VAL_FIELD_TEXT, VAL_FIELD_LONG, VAL_FIELD_REAL, VAL_FIELD_NAME } val_field_type;

typedef struct {
    const char *column;
    val_field_type type;
    size_t offset, size;
    const char *const *names;
} val_field;

#define VAL_FIELD(column, type, record, member) {column, type, offsetof(record, member), sizeof(((record *)0)->member), NULL}
#define VAL_FIELD_ENUM(column, record, member, names) {column, VAL_FIELD_NAME, offsetof(record, member), 0, names}

/* A record type: its fields and the size of one record. */
typedef struct {
    const val_field *fields;
    size_t nfields;
    size_t size;
} val_record;

/* The header row, then one line per record; SPH_EIO on a write error. */
int val_csv_write_records(FILE *f, const val_record *type, const void *records, size_t n);
/* Every record of the file at path into a new array of *n records (free it); the columns found by name,
   errors naming the file, line and column. */
int val_csv_read_records(const char *path, const val_record *type, void **records, size_t *n);

#endif
