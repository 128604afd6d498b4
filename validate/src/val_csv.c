#include "val_csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *val_csv_trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t')
        s++;
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r'))
        *--e = '\0';
    return s;
}

static int val_csv_slurp(const char *path, char **out)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (!f)
        return sph_error(SPH_EIO, "%s: cannot open: %s", path, strerror(errno));
    for (;;) {
        size_t got;
        if (cap - len < 4096) {
            char *nb;
            cap = cap ? 2 * cap : 65536;
            nb = realloc(buf, cap + 1);
            if (!nb) {
                free(buf);
                fclose(f);
                return sph_error(SPH_ENOMEM, "%s: out of memory", path);
            }
            buf = nb;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        free(buf);
        fclose(f);
        return sph_error(SPH_EIO, "%s: read error", path);
    }
    fclose(f);
    buf[len] = '\0';
    if (memchr(buf, '\0', len)) {
        free(buf);
        return sph_error(SPH_EFORMAT, "%s: binary data (NUL byte) in a CSV file", path);
    }
    *out = buf;
    return SPH_OK;
}

static size_t val_csv_split(char *line, char **fields, size_t max)
{
    size_t n = 0;
    char *p = line;
    for (;;) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        if (n < max)
            fields[n] = val_csv_trim(p);
        n++;
        if (!c)
            break;
        p = c + 1;
    }
    return n;
}

static void val_csv_meta_parse(val_csv *t, char *line)
{
    char *body = line + 1, *colon = strchr(body, ':');
    char *key;
    if (!colon)
        return;
    *colon = '\0';
    key = val_csv_trim(body);
    if (*key == '\0' || strchr(key, ' '))
        return;
    t->meta[t->nmeta].key = key;
    t->meta[t->nmeta].value = val_csv_trim(colon + 1);
    t->nmeta++;
}

static int val_csv_count_lines(const char *buf)
{
    int n = 1;
    for (; *buf; buf++)
        n += *buf == '\n';
    return n;
}

int val_csv_read(const char *path, val_csv **out)
{
    val_csv *t;
    char *p, *line;
    int lineno = 0, nlines, rc;
    size_t rowcap;

    *out = NULL;
    t = calloc(1, sizeof *t);
    if (!t)
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    t->path = malloc(strlen(path) + 1);
    if (!t->path) {
        free(t);
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    }
    strcpy(t->path, path);
    rc = val_csv_slurp(path, &t->buf);
    if (rc) {
        val_csv_free(t);
        return rc;
    }
    nlines = val_csv_count_lines(t->buf);
    rowcap = (size_t)nlines;
    t->meta = calloc((size_t)nlines, sizeof *t->meta);
    t->lines = calloc(rowcap, sizeof *t->lines);
    if (!t->meta || !t->lines) {
        val_csv_free(t);
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    }

    for (p = t->buf; p; ) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        line = val_csv_trim(p);
        lineno++;
        p = nl ? nl + 1 : NULL;
        if (*line == '\0')
            continue;
        if (*line == '#') {
            if (!t->names)
                val_csv_meta_parse(t, line);
            continue;
        }
        if (!t->names) {
            size_t i, j, n = 1;
            const char *q;
            for (q = line; *q; q++)
                n += *q == ',';
            t->names = calloc(n, sizeof *t->names);
            if (!t->names) {
                val_csv_free(t);
                return sph_error(SPH_ENOMEM, "%s: out of memory", path);
            }
            val_csv_split(line, t->names, n);
            t->ncols = n;
            t->header_line = lineno;
            for (i = 0; i < n; i++) {
                if (*t->names[i] == '\0') {
                    rc = sph_error(SPH_EFORMAT, "%s:%d: empty column name in header (column %zu)",
                                       path, lineno, i + 1);
                    val_csv_free(t);
                    return rc;
                }
                for (j = 0; j < i; j++)
                    if (strcmp(t->names[i], t->names[j]) == 0) {
                        rc = sph_error(SPH_ECOLUMN, "%s:%d: duplicate column '%s' in header",
                                           path, lineno, t->names[i]);
                        val_csv_free(t);
                        return rc;
                    }
            }
            t->cells = calloc(rowcap * n, sizeof *t->cells);
            if (!t->cells) {
                val_csv_free(t);
                return sph_error(SPH_ENOMEM, "%s: out of memory", path);
            }
            continue;
        }
        {
            size_t n = val_csv_split(line, t->cells + t->nrows * t->ncols, t->ncols);
            if (n != t->ncols) {
                rc = sph_error(SPH_EFORMAT, "%s:%d: %zu fields, the header (line %d) has %zu columns",
                                   path, lineno, n, t->header_line, t->ncols);
                val_csv_free(t);
                return rc;
            }
            t->lines[t->nrows++] = lineno;
        }
    }
    if (!t->names) {
        rc = sph_error(SPH_EEMPTY, "%s:%d: empty file: no header row", path, lineno);
        val_csv_free(t);
        return rc;
    }
    *out = t;
    return SPH_OK;
}

void val_csv_free(val_csv *t)
{
    if (!t)
        return;
    free(t->path);
    free(t->buf);
    free(t->meta);
    free(t->names);
    free(t->cells);
    free(t->lines);
    free(t);
}

int val_csv_column(const val_csv *t, const char *name)
{
    size_t i;
    for (i = 0; i < t->ncols; i++)
        if (strcmp(t->names[i], name) == 0)
            return (int)i;
    return -1;
}

const char *val_csv_meta_get(const val_csv *t, const char *key)
{
    size_t i;
    for (i = t->nmeta; i-- > 0;)
        if (strcmp(t->meta[i].key, key) == 0)
            return t->meta[i].value;
    return NULL;
}

const char *val_csv_cell(const val_csv *t, size_t row, size_t col)
{
    return t->cells[row * t->ncols + col];
}

int val_csv_cell_text(const val_csv *t, size_t r, int c, char *dst, size_t cap)
{
    const char *s = val_csv_cell(t, r, (size_t)c);
    if (strlen(s) >= cap)
        return sph_error(SPH_EFORMAT, "%s:%d: column '%s' too long", t->path, t->lines[r], t->names[c]);
    strcpy(dst, s);
    return SPH_OK;
}

int val_csv_cell_number(const val_csv *t, size_t r, int c, double *x)
{
    const char *s = val_csv_cell(t, r, (size_t)c);
    char *end;
    *x = NAN;
    if (*s == '\0')
        return SPH_OK;
    errno = 0;
    *x = strtod(s, &end);
    if (*end != '\0' || errno)
        return sph_error(SPH_EFORMAT, "%s:%d: column '%s': '%s' is not a number", t->path, t->lines[r],
                             t->names[c], s);
    return SPH_OK;
}

int val_csv_columns(const val_csv *t, const char *const *names, int n, int *c)
{
    int k;
    for (k = 0; k < n; k++) {
        c[k] = val_csv_column(t, names[k]);
        if (c[k] < 0)
            return sph_error(SPH_ECOLUMN, "%s:%d: missing column '%s'", t->path, t->header_line, names[k]);
    }
    return SPH_OK;
}

static void val_csv_put_real(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.9e", x);
}

void val_csv_put_number(FILE *f, double x)
{
    fputc(',', f);
    val_csv_put_real(f, x);
}

int val_csv_write_records(FILE *f, const val_record *type, const void *records, size_t n)
{
    const val_field *fields = type->fields;
    size_t i, k, nfields = type->nfields;
    for (k = 0; k < nfields; k++)
        fprintf(f, "%s%s", k ? "," : "", fields[k].column);
    fputc('\n', f);
    for (i = 0; i < n; i++) {
        const char *rec = (const char *)records + i * type->size;
        for (k = 0; k < nfields; k++) {
            const val_field *d = &fields[k];
            const void *p = rec + d->offset;
            const char *s;
            if (k)
                fputc(',', f);
            if (d->type == VAL_FIELD_REAL)
                val_csv_put_real(f, *(const double *)p);
            else if (d->type == VAL_FIELD_LONG)
                fprintf(f, "%ld", *(const long *)p);
            else if (d->type == VAL_FIELD_NAME)
                fputs(d->names[*(const int *)p], f);
            else
                for (s = p; *s; s++)
                    fputc(*s == ',' ? ';' : (*s == '\n' || *s == '\r') ? ' ' : *s, f);
        }
        fputc('\n', f);
    }
    return ferror(f) ? SPH_EIO : SPH_OK;
}

static int val_csv_field_read(const val_csv *t, size_t r, int c, const val_field *d, char *rec)
{
    void *p = rec + d->offset;
    const char *cell = val_csv_cell(t, r, (size_t)c);
    double x;
    int rc = SPH_OK, k;
    switch (d->type) {
    case VAL_FIELD_TEXT:
        return val_csv_cell_text(t, r, c, p, d->size);
    case VAL_FIELD_REAL:
        return val_csv_cell_number(t, r, c, p);
    case VAL_FIELD_LONG:
        rc = val_csv_cell_number(t, r, c, &x);
        *(long *)p = isnan(x) ? 0 : (long)x;
        return rc;
    case VAL_FIELD_NAME:
        for (k = 0; d->names[k]; k++)
            if (strcmp(cell, d->names[k]) == 0) {
                *(int *)p = k;
                return SPH_OK;
            }
        return sph_error(SPH_EFORMAT, "%s:%d: column '%s': unknown value '%s'", t->path, t->lines[r], d->column,
                         cell);
    }
    return SPH_OK;
}

int val_csv_read_records(const char *path, const val_record *type, void **records, size_t *n)
{
    const val_field *fields = type->fields;
    size_t nfields = type->nfields, elem = type->size;
    val_csv *t;
    int c[32], rc;
    size_t r, k;
    char *out = NULL;

    *records = NULL;
    *n = 0;
    if (nfields > sizeof c / sizeof c[0])
        return sph_error(SPH_EINVAL, "%s: more than %zu columns in a record", path, sizeof c / sizeof c[0]);
    rc = val_csv_read(path, &t);
    if (rc)
        return rc;
    for (k = 0; k < nfields && !rc; k++) {
        c[k] = val_csv_column(t, fields[k].column);
        if (c[k] < 0)
            rc = sph_error(SPH_ECOLUMN, "%s:%d: missing column '%s'", path, t->header_line, fields[k].column);
    }
    if (!rc && !(out = calloc(t->nrows ? t->nrows : 1, elem)))
        rc = sph_error(SPH_ENOMEM, "%s: out of memory", path);
    for (r = 0; r < t->nrows && !rc; r++)
        for (k = 0; k < nfields && !rc; k++)
            rc = val_csv_field_read(t, r, c[k], &fields[k], out + r * elem);
    if (rc)
        free(out);
    else {
        *records = out;
        *n = t->nrows;
    }
    val_csv_free(t);
    return rc;
}
