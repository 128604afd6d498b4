#include "val_series.h"

#include <math.h>
#include <stdlib.h>

static int val_series_parse(val_series *s)
{
    const val_csv *t = s->csv;
    size_t r, c;
    for (r = 0; r < t->nrows; r++)
        for (c = 0; c < t->ncols; c++) {
            const char *cell = val_csv_cell(t, r, c);
            char *end;
            double x;
            if (*cell == '\0')
                return sph_error(SPH_EFORMAT, "%s:%d: column '%s' is empty",
                                     t->path, t->lines[r], t->names[c]);
            x = strtod(cell, &end);
            if (*end != '\0')
                return sph_error(SPH_EFORMAT, "%s:%d: column '%s': '%s' is not a number",
                                     t->path, t->lines[r], t->names[c], cell);
            if (isnan(x))
                return sph_error(SPH_ENAN, "%s:%d: column '%s' is NaN",
                                     t->path, t->lines[r], t->names[c]);
            if (!isfinite(x))
                return sph_error(SPH_ENAN, "%s:%d: column '%s' is infinite or out of range ('%s')",
                                     t->path, t->lines[r], t->names[c], cell);
            s->v[r * t->ncols + c] = x;
        }
    return SPH_OK;
}

static int val_series_check_time(const val_series *s)
{
    size_t r;
    for (r = 1; r < s->nrows; r++) {
        double a = val_series_time(s, r - 1), b = val_series_time(s, r);
        if (!(b > a))
            return sph_error(SPH_ETIME, "%s:%d: t = %.17g does not follow t = %.17g (line %d): times must increase",
                                 s->csv->path, s->csv->lines[r], b, a, s->csv->lines[r - 1]);
    }
    return SPH_OK;
}

int val_series_read(const char *path, val_series **out)
{
    val_series *s;
    int rc;
    *out = NULL;
    s = calloc(1, sizeof *s);
    if (!s)
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    rc = val_csv_read(path, &s->csv);
    if (rc) {
        free(s);
        return rc;
    }
    s->nrows = s->csv->nrows;
    s->ncols = s->csv->ncols;
    if (s->nrows == 0) {
        rc = sph_error(SPH_EEMPTY, "%s:%d: no data rows after the header", path, s->csv->header_line);
        val_series_free(s);
        return rc;
    }
    s->v = malloc(s->nrows * s->ncols * sizeof *s->v);
    if (!s->v) {
        val_series_free(s);
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    }
    s->it = val_csv_column(s->csv, "t");
    if (s->it < 0) {
        rc = sph_error(SPH_ECOLUMN, "%s:%d: missing column 't' in the header", path, s->csv->header_line);
        val_series_free(s);
        return rc;
    }
    rc = val_series_parse(s);
    if (!rc)
        rc = val_series_check_time(s);
    if (rc) {
        val_series_free(s);
        return rc;
    }
    *out = s;
    return SPH_OK;
}

void val_series_free(val_series *s)
{
    if (!s)
        return;
    val_csv_free(s->csv);
    free(s->v);
    free(s);
}

int val_series_column(const val_series *s, const char *name)
{
    int c = val_csv_column(s->csv, name);
    if (c < 0)
        sph_error(SPH_ECOLUMN, "%s:%d: missing column '%s' in the header",
                      s->csv->path, s->csv->header_line, name);
    return c;
}

int val_series_columns(const val_series *s, const char *const *names, int *idx, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        idx[i] = val_series_column(s, names[i]);
        if (idx[i] < 0)
            return SPH_ECOLUMN;
    }
    return SPH_OK;
}

double val_series_get(const val_series *s, size_t row, int col)
{
    return s->v[row * s->ncols + (size_t)col];
}

double val_series_time(const val_series *s, size_t row)
{
    return val_series_get(s, row, s->it);
}

int val_series_line(const val_series *s, size_t row)
{
    return s->csv->lines[row];
}

const char *val_series_path(const val_series *s)
{
    return s->csv->path;
}

const char *val_series_meta(const val_series *s, const char *key)
{
    return val_csv_meta_get(s->csv, key);
}
