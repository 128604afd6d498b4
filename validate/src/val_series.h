#ifndef VAL_SERIES_H
#define VAL_SERIES_H

#include <stddef.h>

#include "val_csv.h"

/* A time series (SPEC section 8): numeric columns read by name, column "t" strictly
   increasing, every value finite. */
typedef struct {
    val_csv *csv;
    size_t nrows;
    size_t ncols;
    double *v;
    int it;
} val_series;

int val_series_read(const char *path, val_series **out);
void val_series_free(val_series *s);
int val_series_column(const val_series *s, const char *name);
int val_series_columns(const val_series *s, const char *const *names, int *idx, size_t n);
double val_series_get(const val_series *s, size_t row, int col);
double val_series_time(const val_series *s, size_t row);
int val_series_line(const val_series *s, size_t row);
const char *val_series_path(const val_series *s);
const char *val_series_meta(const val_series *s, const char *key);

#endif
