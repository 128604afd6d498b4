#ifndef SPH_SERIES_H
#define SPH_SERIES_H

#include <stddef.h>

#include "sph_csv.h"

/* A time series (SPEC section 8): numeric columns read by name, column "t" strictly
   increasing, every value finite. */
typedef struct {
    sph_csv *csv;
    size_t nrows;
    size_t ncols;
    double *v;
    int it;
} sph_series;

int sph_series_read(const char *path, sph_series **out, sph_error *err);
void sph_series_free(sph_series *s);
int sph_series_column(const sph_series *s, const char *name, sph_error *err);
int sph_series_columns(const sph_series *s, const char *const *names, int *idx, size_t n, sph_error *err);
double sph_series_get(const sph_series *s, size_t row, int col);
double sph_series_time(const sph_series *s, size_t row);
int sph_series_line(const sph_series *s, size_t row);
const char *sph_series_path(const sph_series *s);
const char *sph_series_meta(const sph_series *s, const char *key);

#endif
