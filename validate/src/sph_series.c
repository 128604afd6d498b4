#include "sph_series.h"

#include <math.h>
#include <stdlib.h>

static int sph_series_parse(sph_series *s, sph_error *err)
{
    const sph_csv *t = s->csv;
    size_t r, c;
    for (r = 0; r < t->nrows; r++)
        for (c = 0; c < t->ncols; c++) {
            const char *cell = sph_csv_cell(t, r, c);
            char *end;
            double x;
            if (*cell == '\0')
                return sph_error_set(err, SPH_EFORMAT, "%s:%d: column '%s' is empty",
                                     t->path, t->lines[r], t->names[c]);
            x = strtod(cell, &end);
            if (*end != '\0')
                return sph_error_set(err, SPH_EFORMAT, "%s:%d: column '%s': '%s' is not a number",
                                     t->path, t->lines[r], t->names[c], cell);
            if (isnan(x))
                return sph_error_set(err, SPH_ENAN, "%s:%d: column '%s' is NaN",
                                     t->path, t->lines[r], t->names[c]);
            if (!isfinite(x))
                return sph_error_set(err, SPH_ENAN, "%s:%d: column '%s' is infinite or out of range ('%s')",
                                     t->path, t->lines[r], t->names[c], cell);
            s->v[r * t->ncols + c] = x;
        }
    return SPH_OK;
}

static int sph_series_check_time(const sph_series *s, sph_error *err)
{
    size_t r;
    for (r = 1; r < s->nrows; r++) {
        double a = sph_series_time(s, r - 1), b = sph_series_time(s, r);
        if (!(b > a))
            return sph_error_set(err, SPH_ETIME, "%s:%d: t = %.17g does not follow t = %.17g (line %d): times must increase",
                                 s->csv->path, s->csv->lines[r], b, a, s->csv->lines[r - 1]);
    }
    return SPH_OK;
}

int sph_series_read(const char *path, sph_series **out, sph_error *err)
{
    sph_series *s;
    int rc;
    *out = NULL;
    s = calloc(1, sizeof *s);
    if (!s)
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", path);
    rc = sph_csv_read(path, &s->csv, err);
    if (rc) {
        free(s);
        return rc;
    }
    s->nrows = s->csv->nrows;
    s->ncols = s->csv->ncols;
    if (s->nrows == 0) {
        rc = sph_error_set(err, SPH_EEMPTY, "%s:%d: no data rows after the header", path, s->csv->header_line);
        sph_series_free(s);
        return rc;
    }
    s->v = malloc(s->nrows * s->ncols * sizeof *s->v);
    if (!s->v) {
        sph_series_free(s);
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", path);
    }
    s->it = sph_csv_column(s->csv, "t");
    if (s->it < 0) {
        rc = sph_error_set(err, SPH_ECOLUMN, "%s:%d: missing column 't' in the header", path, s->csv->header_line);
        sph_series_free(s);
        return rc;
    }
    rc = sph_series_parse(s, err);
    if (!rc)
        rc = sph_series_check_time(s, err);
    if (rc) {
        sph_series_free(s);
        return rc;
    }
    *out = s;
    return SPH_OK;
}

void sph_series_free(sph_series *s)
{
    if (!s)
        return;
    sph_csv_free(s->csv);
    free(s->v);
    free(s);
}

int sph_series_column(const sph_series *s, const char *name, sph_error *err)
{
    int c = sph_csv_column(s->csv, name);
    if (c < 0)
        sph_error_set(err, SPH_ECOLUMN, "%s:%d: missing column '%s' in the header",
                      s->csv->path, s->csv->header_line, name);
    return c;
}

int sph_series_columns(const sph_series *s, const char *const *names, int *idx, size_t n, sph_error *err)
{
    size_t i;
    for (i = 0; i < n; i++) {
        idx[i] = sph_series_column(s, names[i], err);
        if (idx[i] < 0)
            return SPH_ECOLUMN;
    }
    return SPH_OK;
}

double sph_series_get(const sph_series *s, size_t row, int col)
{
    return s->v[row * s->ncols + (size_t)col];
}

double sph_series_time(const sph_series *s, size_t row)
{
    return sph_series_get(s, row, s->it);
}

int sph_series_line(const sph_series *s, size_t row)
{
    return s->csv->lines[row];
}

const char *sph_series_path(const sph_series *s)
{
    return s->csv->path;
}

const char *sph_series_meta(const sph_series *s, const char *key)
{
    return sph_csv_meta_get(s->csv, key);
}
