#include "sph_table.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_csv.h"
#include "sph_report.h"

/* the input columns, in the order of the harness's header */
enum {
    SPH_TABLE_COL_CASE,
    SPH_TABLE_COL_METHOD,
    SPH_TABLE_COL_RES,
    SPH_TABLE_COL_H,
    SPH_TABLE_COL_METRIC,
    SPH_TABLE_COL_VALUE,
    SPH_TABLE_COL_WALL,
    SPH_TABLE_COL_NCOLS
};

static const char *const sph_table_columns[SPH_TABLE_COL_NCOLS] = {"case",   "method", "resolution", "h",
                                                                   "metric", "value",  "wall_s"};

/* ---- the fit ---- */

static int sph_table_usable(double h, double e)
{
    return isfinite(h) && h > 0.0 && isfinite(e) && e > 0.0;
}

int sph_table_fit(const double *h, const double *e, size_t n, sph_order_fit *fit, sph_error *err)
{
    double *hh, *ee;
    size_t i, m = 0;
    int rc;

    fit->slope = fit->stderr_slope = fit->intercept = NAN;
    fit->n = 0;
    for (i = 0; i < n; i++)
        m += (size_t)sph_table_usable(h[i], e[i]);
    if (m < 2) {
        fit->n = m;
        return SPH_OK;
    }
    hh = malloc(m * sizeof *hh);
    ee = malloc(m * sizeof *ee);
    if (!hh || !ee) {
        free(hh);
        free(ee);
        return sph_error_set(err, SPH_ENOMEM, "out of memory");
    }
    for (i = 0, m = 0; i < n; i++)
        if (sph_table_usable(h[i], e[i])) {
            hh[m] = h[i];
            ee[m++] = e[i];
        }
    rc = sph_order_fit_loglog(hh, ee, m, fit, err);
    free(hh);
    free(ee);
    return rc;
}

/* ---- reading the rows ---- */

static int sph_table_cell_name(const sph_csv *c, size_t r, int col, char *dst, size_t cap, sph_error *err)
{
    int rc = sph_csv_cell_text(c, r, col, dst, cap, err);
    if (!rc && dst[0] == '\0')
        rc = sph_error_set(err, SPH_EFORMAT, "%s:%d: column '%s' is empty", c->path, c->lines[r], c->names[col]);
    return rc;
}

static int sph_table_cell_resolution(const sph_csv *c, size_t r, int col, long *out, sph_error *err)
{
    const char *s = sph_csv_cell(c, r, (size_t)col);
    char *end;
    errno = 0;
    *out = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || errno || *out <= 0)
        return sph_error_set(err, SPH_EFORMAT,
                             "%s:%d: column 'resolution': '%s' is not a positive integer (particles or P2 nodes)",
                             c->path, c->lines[r], s);
    return SPH_OK;
}

static int sph_table_cell_h(const sph_csv *c, size_t r, int col, double *h, sph_error *err)
{
    int rc = sph_csv_cell_number(c, r, col, h, err);
    if (!rc && !(isfinite(*h) && *h > 0.0))
        rc = sph_error_set(err, SPH_EFORMAT, "%s:%d: column 'h': '%s': the grid spacing must be a number > 0",
                           c->path, c->lines[r], sph_csv_cell(c, r, (size_t)col));
    return rc;
}

static int sph_table_cell_value(const sph_csv *c, size_t r, int col, double *v, sph_error *err)
{
    int rc = sph_csv_cell_number(c, r, col, v, err);
    if (!rc && *v < 0.0)
        rc = sph_error_set(err, SPH_EFORMAT, "%s:%d: column 'value': %s: an error is not negative", c->path,
                           c->lines[r], sph_csv_cell(c, r, (size_t)col));
    return rc;
}

static int sph_table_row_read(const sph_csv *c, size_t r, const int *col, sph_table_row *row, sph_error *err)
{
    int rc;
    memset(row, 0, sizeof *row);
    row->line = c->lines[r];
    row->pair = NAN;
    rc = sph_table_cell_name(c, r, col[SPH_TABLE_COL_CASE], row->case_name, sizeof row->case_name, err);
    if (!rc)
        rc = sph_table_cell_name(c, r, col[SPH_TABLE_COL_METHOD], row->method, sizeof row->method, err);
    if (!rc)
        rc = sph_table_cell_name(c, r, col[SPH_TABLE_COL_METRIC], row->metric, sizeof row->metric, err);
    if (!rc)
        rc = sph_table_cell_resolution(c, r, col[SPH_TABLE_COL_RES], &row->resolution, err);
    if (!rc)
        rc = sph_table_cell_h(c, r, col[SPH_TABLE_COL_H], &row->h, err);
    if (!rc)
        rc = sph_table_cell_value(c, r, col[SPH_TABLE_COL_VALUE], &row->value, err);
    if (!rc)
        rc = sph_csv_cell_number(c, r, col[SPH_TABLE_COL_WALL], &row->wall_s, err);
    return rc;
}

static int sph_table_same_group(const sph_table_row *a, const sph_table_row *b)
{
    return strcmp(a->case_name, b->case_name) == 0 && strcmp(a->metric, b->metric) == 0;
}

static int sph_table_same_series(const sph_table_row *a, const sph_table_row *b)
{
    return sph_table_same_group(a, b) && strcmp(a->method, b->method) == 0;
}

/* case, metric, method, resolution, then the line: a duplicate follows its first occurrence */
static int sph_table_row_cmp(const void *pa, const void *pb)
{
    const sph_table_row *a = pa, *b = pb;
    int c = strcmp(a->case_name, b->case_name);
    if (!c)
        c = strcmp(a->metric, b->metric);
    if (!c)
        c = strcmp(a->method, b->method);
    if (!c)
        c = (a->resolution > b->resolution) - (a->resolution < b->resolution);
    if (!c)
        c = (a->line > b->line) - (a->line < b->line);
    return c;
}

static int sph_table_long_cmp(const void *pa, const void *pb)
{
    long a = *(const long *)pa, b = *(const long *)pb;
    return (a > b) - (a < b);
}

/* After sorting: no duplicate (case, method, resolution, metric); h decreasing as the resolution grows. */
static int sph_table_check(const sph_table *t, sph_error *err)
{
    size_t i;
    for (i = 1; i < t->nrows; i++) {
        const sph_table_row *a = &t->rows[i - 1], *b = &t->rows[i];
        if (!sph_table_same_series(a, b))
            continue;
        if (a->resolution == b->resolution)
            return sph_error_set(err, SPH_EFORMAT,
                                 "%s:%d: duplicate row: case '%s', method '%s', resolution %ld, metric '%s' "
                                 "is already at line %d",
                                 t->path, b->line, b->case_name, b->method, b->resolution, b->metric, a->line);
        if (!(b->h < a->h))
            return sph_error_set(err, SPH_EFORMAT,
                                 "%s:%d: h = %g at resolution %ld is not smaller than h = %g at the coarser "
                                 "resolution %ld (line %d) of case '%s', method '%s', metric '%s'",
                                 t->path, b->line, b->h, b->resolution, a->h, a->resolution, a->line, b->case_name,
                                 b->method, b->metric);
    }
    return SPH_OK;
}

static int sph_table_rows_read(const sph_csv *c, sph_table *t, sph_error *err)
{
    int col[SPH_TABLE_COL_NCOLS], rc;
    size_t r;
    rc = sph_csv_columns(c, sph_table_columns, SPH_TABLE_COL_NCOLS, col, err);
    if (rc)
        return rc;
    if (c->nrows == 0)
        return sph_error_set(err, SPH_EEMPTY, "%s:%d: no data rows below the header", c->path, c->header_line);
    t->rows = calloc(c->nrows, sizeof *t->rows);
    if (!t->rows)
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", c->path);
    for (r = 0; r < c->nrows; r++) {
        rc = sph_table_row_read(c, r, col, &t->rows[r], err);
        if (rc)
            return rc;
    }
    t->nrows = c->nrows;
    qsort(t->rows, t->nrows, sizeof *t->rows, sph_table_row_cmp);
    return sph_table_check(t, err);
}

/* ---- series, pair orders, fits, groups ---- */

/* Each finite level against the previous finite level of its method. */
static void sph_table_pairs(sph_table_row *r, size_t n)
{
    size_t i, prev = n;
    for (i = 0; i < n; i++) {
        if (!sph_table_usable(r[i].h, r[i].value))
            continue;
        if (prev < n) {
            r[i].pair = sph_order_pair(r[prev].value, r[i].value, r[prev].h, r[i].h);
            r[i].pair_resolution = r[prev].resolution;
        }
        prev = i;
    }
}

static int sph_table_series_fit(const sph_table *t, sph_table_series *s, sph_error *err)
{
    const sph_table_row *r = &t->rows[s->first];
    double *h = malloc(s->n * sizeof *h), *e = malloc(s->n * sizeof *e);
    size_t i;
    int rc;
    if (!h || !e) {
        free(h);
        free(e);
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", t->path);
    }
    for (i = 0; i < s->n; i++) {
        h[i] = r[i].h;
        e[i] = r[i].value;
    }
    rc = sph_table_fit(h, e, s->n, &s->fit, err);
    free(h);
    free(e);
    if (rc) {
        char msg[sizeof err->msg];
        sph_error_copy(msg, sizeof msg, err->msg);
        rc = sph_error_set(err, rc, "%s: case '%s', metric '%s', method '%s': %s", t->path, r->case_name, r->metric,
                           r->method, msg);
    }
    return rc;
}

static int sph_table_series_build(sph_table *t, sph_error *err)
{
    size_t i, k = 0;
    int rc;
    t->nseries = 1;
    for (i = 1; i < t->nrows; i++)
        t->nseries += (size_t)!sph_table_same_series(&t->rows[i - 1], &t->rows[i]);
    t->series = calloc(t->nseries, sizeof *t->series);
    if (!t->series)
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", t->path);
    for (i = 0; i < t->nrows; i++) {
        if (i > 0 && !sph_table_same_series(&t->rows[i - 1], &t->rows[i]))
            k++;
        if (t->series[k].n == 0)
            t->series[k].first = i;
        t->series[k].n++;
    }
    for (k = 0; k < t->nseries; k++) {
        sph_table_pairs(&t->rows[t->series[k].first], t->series[k].n);
        rc = sph_table_series_fit(t, &t->series[k], err);
        if (rc)
            return rc;
    }
    return SPH_OK;
}

/* The union of the resolutions of the group's series into res (ascending, distinct); returns how many. */
static size_t sph_table_group_res(const sph_table *t, const sph_table_group *g, long *res)
{
    const sph_table_series *s0 = &t->series[g->first], *s1 = &t->series[g->first + g->n - 1];
    size_t i, n = 0, m = 0;
    for (i = s0->first; i < s1->first + s1->n; i++)
        res[n++] = t->rows[i].resolution;
    qsort(res, n, sizeof *res, sph_table_long_cmp);
    for (i = 0; i < n; i++)
        if (m == 0 || res[i] != res[m - 1])
            res[m++] = res[i];
    return m;
}

static int sph_table_groups_build(sph_table *t, sph_error *err)
{
    size_t i, k = 0, used = 0;
    t->ngroups = 1;
    for (i = 1; i < t->nseries; i++)
        t->ngroups += (size_t)!sph_table_same_group(&t->rows[t->series[i - 1].first], &t->rows[t->series[i].first]);
    t->groups = calloc(t->ngroups, sizeof *t->groups);
    t->res = malloc(t->nrows * sizeof *t->res);
    if (!t->groups || !t->res)
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", t->path);
    for (i = 0; i < t->nseries; i++) {
        if (i > 0 && !sph_table_same_group(&t->rows[t->series[i - 1].first], &t->rows[t->series[i].first]))
            k++;
        if (t->groups[k].n == 0)
            t->groups[k].first = i;
        t->groups[k].n++;
    }
    for (k = 0; k < t->ngroups; k++) {
        t->groups[k].res = t->res + used;
        t->groups[k].nres = sph_table_group_res(t, &t->groups[k], t->res + used);
        used += t->groups[k].nres;
    }
    return SPH_OK;
}

int sph_table_read(const char *path, sph_table **out, sph_error *err)
{
    sph_csv *c = NULL;
    sph_table *t;
    int rc;

    *out = NULL;
    t = calloc(1, sizeof *t);
    if (!t || !(t->path = malloc(strlen(path) + 1))) {
        free(t);
        return sph_error_set(err, SPH_ENOMEM, "%s: out of memory", path);
    }
    strcpy(t->path, path);
    rc = sph_csv_read(path, &c, err);
    if (!rc)
        rc = sph_table_rows_read(c, t, err);
    sph_csv_free(c);
    if (!rc)
        rc = sph_table_series_build(t, err);
    if (!rc)
        rc = sph_table_groups_build(t, err);
    if (rc) {
        sph_table_free(t);
        return rc;
    }
    *out = t;
    return SPH_OK;
}

void sph_table_free(sph_table *t)
{
    if (!t)
        return;
    free(t->path);
    free(t->rows);
    free(t->series);
    free(t->groups);
    free(t->res);
    free(t);
}

int sph_table_has_metric(const sph_table *t, const char *metric)
{
    size_t i;
    for (i = 0; i < t->nrows; i++)
        if (strcmp(t->rows[i].metric, metric) == 0)
            return 1;
    return 0;
}

/* ---- --expected metric=order,... ---- */

static char *sph_table_trim(char *s)
{
    char *e;
    while (*s == ' ')
        s++;
    e = s + strlen(s);
    while (e > s && e[-1] == ' ')
        *--e = '\0';
    return s;
}

static int sph_table_expected_find(const sph_table_expected *ex, const char *metric)
{
    size_t i;
    for (i = 0; i < ex->n; i++)
        if (strcmp(ex->metric[i], metric) == 0)
            return (int)i;
    return -1;
}

static int sph_table_expected_item(const char *spec, const char *s, size_t len, sph_table_expected *ex,
                                   sph_error *err)
{
    char item[128], *eq, *name, *num, *end;
    double x;
    if (len >= sizeof item)
        return sph_error_set(err, SPH_EUSAGE, "--expected '%s': an entry is too long", spec);
    memcpy(item, s, len);
    item[len] = '\0';
    eq = strchr(item, '=');
    if (!eq)
        return sph_error_set(err, SPH_EUSAGE, "--expected '%s': '%s' is not metric=order", spec, item);
    *eq = '\0';
    name = sph_table_trim(item);
    num = sph_table_trim(eq + 1);
    if (*name == '\0' || strlen(name) >= sizeof ex->metric[0])
        return sph_error_set(err, SPH_EUSAGE, "--expected '%s': '%s' is not a metric name", spec, name);
    if (sph_table_expected_find(ex, name) >= 0)
        return sph_error_set(err, SPH_EUSAGE, "--expected '%s': metric '%s' given twice", spec, name);
    if (ex->n == SPH_TABLE_MAX_EXPECTED)
        return sph_error_set(err, SPH_EUSAGE, "--expected '%s': more than %d metrics", spec, SPH_TABLE_MAX_EXPECTED);
    errno = 0;
    x = strtod(num, &end);
    if (*num == '\0' || *end != '\0' || errno || !isfinite(x))
        return sph_error_set(err, SPH_EUSAGE, "--expected '%s': order '%s' of metric '%s' is not a number", spec,
                             num, name);
    strcpy(ex->metric[ex->n], name);
    ex->order[ex->n++] = x;
    return SPH_OK;
}

int sph_table_expected_parse(const char *spec, sph_table_expected *ex, sph_error *err)
{
    const char *p = spec;
    ex->n = 0;
    if (!spec)
        return SPH_OK;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        int rc = sph_table_expected_item(spec, p, len, ex, err);
        if (rc)
            return rc;
        if (!comma)
            return SPH_OK;
        p = comma + 1;
    }
}

double sph_table_expected_get(const sph_table_expected *ex, const char *metric)
{
    int k = ex ? sph_table_expected_find(ex, metric) : -1;
    return k < 0 ? NAN : ex->order[k];
}

/* ---- formatting ---- */

static const char *sph_table_fmt(char *buf, size_t cap, double x, const char *fmt, const char *none)
{
    if (isfinite(x))
        snprintf(buf, cap, fmt, x);
    else
        snprintf(buf, cap, "%s", none);
    return buf;
}

/* The level of series s at resolution res, NULL if it has none. */
static const sph_table_row *sph_table_at(const sph_table *t, const sph_table_series *s, long res)
{
    size_t i;
    for (i = s->first; i < s->first + s->n; i++)
        if (t->rows[i].resolution == res)
            return &t->rows[i];
    return NULL;
}

static const sph_table_row *sph_table_series_row(const sph_table *t, size_t series)
{
    return &t->rows[t->series[series].first];
}

static const char *sph_table_levels_word(size_t n)
{
    return n == 1 ? "level" : "levels";
}

/* ---- PREFIX.md ---- */

static void sph_table_md_cells(FILE *f, const sph_table_row *r)
{
    char e[32], p[32], w[32];
    if (!r) {
        fputs("  |  |  |", f);
        return;
    }
    fprintf(f, " %s | %s | %s |", sph_table_fmt(e, sizeof e, r->value, "%.3e", "-"),
            sph_table_fmt(p, sizeof p, r->pair, "%.2f", "-"), sph_table_fmt(w, sizeof w, r->wall_s, "%.3g", "-"));
}

/* "\xc2\xb1" is the plus-minus sign in UTF-8 */
static void sph_table_md_fit(FILE *f, const sph_table_series *s, const char *method, double expected)
{
    char b[2][32];
    fprintf(f, "- %s: slope %s", method, sph_table_fmt(b[0], sizeof b[0], s->fit.slope, "%.2f", "-"));
    if (s->fit.n >= 2)
        fprintf(f, " \xc2\xb1 %s", sph_table_fmt(b[1], sizeof b[1], s->fit.stderr_slope, "%.2f", "-"));
    fprintf(f, " (%zu %s)", s->fit.n, sph_table_levels_word(s->fit.n));
    if (isfinite(expected))
        fprintf(f, ", expected %g", expected);
    fputc('\n', f);
}

static void sph_table_md_group(FILE *f, const sph_table *t, const sph_table_group *g, const sph_table_info *info)
{
    const sph_table_row *r0 = sph_table_series_row(t, g->first);
    size_t i, k;
    fprintf(f, "## Case `%s`, metric `%s`\n\n| resolution |", r0->case_name, r0->metric);
    for (k = g->first; k < g->first + g->n; k++) {
        const char *m = sph_table_series_row(t, k)->method;
        fprintf(f, " %s %s | %s p | %s wall (s) |", m, r0->metric, m, m);
    }
    fputs("\n|--:|", f);
    for (k = 0; k < g->n; k++)
        fputs("--:|--:|--:|", f);
    fputc('\n', f);
    for (i = 0; i < g->nres; i++) {
        fprintf(f, "| %ld |", g->res[i]);
        for (k = g->first; k < g->first + g->n; k++)
            sph_table_md_cells(f, sph_table_at(t, &t->series[k], g->res[i]));
        fputc('\n', f);
    }
    fputc('\n', f);
    for (k = g->first; k < g->first + g->n; k++)
        sph_table_md_fit(f, &t->series[k], sph_table_series_row(t, k)->method,
                         sph_table_expected_get(info->expected, r0->metric));
    fputc('\n', f);
}

static void sph_table_md(FILE *f, const sph_table *t, const sph_table_info *info)
{
    size_t k;
    fprintf(f, "# %s\n\n- Input: `%s`\n- Generated: %s\n- Code version: `%s`\n\n", info->title, t->path,
            info->generated, info->code_version);
    fputs("Per method: the error e, the observed order p = log(e_prev/e)/log(h_prev/h) against the method's next "
          "coarser resolution with a finite error (\"-\" for the first), and the run's wall time in seconds. "
          "\"-\" marks a failed run (no error), an empty cell a resolution the method did not run. Below each "
          "table: the least-squares slope of log e on log h over the method's finite levels \xc2\xb1 its standard "
          "error (\"-\" with fewer than 3 levels). Every figure is in the .csv beside this file.\n\n", f);
    for (k = 0; k < t->ngroups; k++)
        sph_table_md_group(f, t, &t->groups[k], info);
}

/* ---- PREFIX.csv ---- */

static void sph_table_csv_num(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, ",%.9e", x);
    else
        fputc(',', f);
}

static void sph_table_csv_level(FILE *f, const sph_table_row *r)
{
    fprintf(f, "%s,%s,%s,level,%ld", r->case_name, r->metric, r->method, r->resolution);
    sph_table_csv_num(f, r->h);
    sph_table_csv_num(f, r->value);
    sph_table_csv_num(f, r->pair);
    if (r->pair_resolution > 0)
        fprintf(f, ",%ld", r->pair_resolution);
    else
        fputc(',', f);
    sph_table_csv_num(f, r->wall_s);
    fputs(",,,,,\n", f);
}

static void sph_table_csv_fit(FILE *f, const sph_table_row *r, const sph_table_series *s, double expected)
{
    fprintf(f, "%s,%s,%s,fit,,,,,,", r->case_name, r->metric, r->method);
    sph_table_csv_num(f, s->fit.slope);
    sph_table_csv_num(f, s->fit.stderr_slope);
    sph_table_csv_num(f, s->fit.intercept);
    fprintf(f, ",%zu", s->fit.n);
    sph_table_csv_num(f, expected);
    fputc('\n', f);
}

static void sph_table_csv(FILE *f, const sph_table *t, const sph_table_info *info)
{
    size_t k, i;
    fprintf(f, "# title: %s\n# input: %s\n# generated: %s\n# code_version: %s\n", info->title, t->path,
            info->generated, info->code_version);
    fputs("case,metric,method,kind,resolution,h,error,pair_order,pair_resolution,wall_s,slope,stderr,intercept,"
          "levels,expected_order\n", f);
    for (k = 0; k < t->nseries; k++) {
        const sph_table_series *s = &t->series[k];
        for (i = s->first; i < s->first + s->n; i++)
            sph_table_csv_level(f, &t->rows[i]);
        sph_table_csv_fit(f, &t->rows[s->first], s,
                          sph_table_expected_get(info->expected, t->rows[s->first].metric));
    }
}

/* ---- PREFIX.tex ---- */

static void sph_table_tex_sci(FILE *f, double x)
{
    char buf[32], *e;
    if (!isfinite(x)) {
        fputs("--", f);
        return;
    }
    snprintf(buf, sizeof buf, "%.3e", x);
    e = strchr(buf, 'e');
    if (!e) {
        fputs(buf, f);
        return;
    }
    *e = '\0';
    fprintf(f, "$%s\\times10^{%d}$", buf, (int)strtol(e + 1, NULL, 10));
}

static void sph_table_tex_fixed(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "$%.2f$", x);
    else
        fputs("--", f);
}

static void sph_table_tex_cells(FILE *f, const sph_table_row *r)
{
    if (!r) {
        fputs(" & & &", f);
        return;
    }
    fputs(" & ", f);
    sph_table_tex_sci(f, r->value);
    fputs(" & ", f);
    sph_table_tex_fixed(f, r->pair);
    fputs(" & ", f);
    sph_report_tex_num(f, isfinite(r->wall_s) ? r->wall_s : NAN, "--");
}

static void sph_table_tex_head(FILE *f, const sph_table *t, const sph_table_group *g)
{
    const sph_table_row *r0 = sph_table_series_row(t, g->first);
    size_t k;
    fputs("\\begin{tabular}{r", f);
    for (k = 0; k < g->n; k++)
        fputs("rrr", f);
    fputs("}\n\\toprule\n", f);
    for (k = g->first; k < g->first + g->n; k++) {
        fputs(" & \\multicolumn{3}{c}{", f);
        sph_report_tex_str(f, sph_table_series_row(t, k)->method);
        fputc('}', f);
    }
    fputs(" \\\\\n", f);
    for (k = 0; k < g->n; k++)
        fprintf(f, "\\cmidrule(lr){%zu-%zu}", 2 + 3 * k, 4 + 3 * k);
    fputs("\n$N$", f);
    for (k = 0; k < g->n; k++) {
        fputs(" & ", f);
        sph_report_tex_str(f, r0->metric);
        fputs(" & $p$ & wall (s)", f);
    }
    fputs(" \\\\\n\\midrule\n", f);
}

static void sph_table_tex_fit(FILE *f, const sph_table_series *s, const char *method, double expected)
{
    sph_report_tex_str(f, method);
    fputs(": slope ", f);
    if (s->fit.n >= 2 && isfinite(s->fit.stderr_slope))
        fprintf(f, "$%.2f \\pm %.2f$", s->fit.slope, s->fit.stderr_slope);
    else if (s->fit.n >= 2)
        fprintf(f, "$%.2f \\pm{}$ --", s->fit.slope);
    else
        fputs("--", f);
    fprintf(f, " (%zu %s)", s->fit.n, sph_table_levels_word(s->fit.n));
    if (isfinite(expected))
        fprintf(f, ", expected %g", expected);
    fputs("\\par\n", f);
}

static void sph_table_tex_group(FILE *f, const sph_table *t, const sph_table_group *g, const sph_table_info *info)
{
    const sph_table_row *r0 = sph_table_series_row(t, g->first);
    size_t i, k;
    fputs("\\begin{table}[htbp]\n\\centering\n\\caption{", f);
    sph_report_tex_str(f, info->title);
    fputs(": case ", f);
    sph_report_tex_str(f, r0->case_name);
    fputs(", metric ", f);
    sph_report_tex_str(f, r0->metric);
    fputs("}\n", f);
    sph_table_tex_head(f, t, g);
    for (i = 0; i < g->nres; i++) {
        fprintf(f, "%ld", g->res[i]);
        for (k = g->first; k < g->first + g->n; k++)
            sph_table_tex_cells(f, sph_table_at(t, &t->series[k], g->res[i]));
        fputs(" \\\\\n", f);
    }
    fputs("\\bottomrule\n\\end{tabular}\n\n\\smallskip\n{\\footnotesize\n", f);
    for (k = g->first; k < g->first + g->n; k++)
        sph_table_tex_fit(f, &t->series[k], sph_table_series_row(t, k)->method,
                          sph_table_expected_get(info->expected, r0->metric));
    fputs("}\n\\end{table}\n\n", f);
}

static void sph_table_tex(FILE *f, const sph_table *t, const sph_table_info *info)
{
    size_t k;
    fputs("% sphsolid convergence tables (sph_table); needs \\usepackage{booktabs}\n", f);
    fprintf(f, "%% input: %s\n%% generated: %s, code version %s\n", t->path, info->generated, info->code_version);
    for (k = 0; k < t->ngroups; k++)
        sph_table_tex_group(f, t, &t->groups[k], info);
}

/* ---- writing the three files ---- */

typedef void (*sph_table_writer)(FILE *f, const sph_table *t, const sph_table_info *info);

static int sph_table_write_tmp(const char *tmp, sph_table_writer w, const sph_table *t, const sph_table_info *info,
                               sph_error *err)
{
    FILE *f = fopen(tmp, "w");
    int bad;
    if (!f)
        return sph_error_set(err, SPH_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    w(f, t, info);
    bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        remove(tmp);
        return sph_error_set(err, SPH_EIO, "%s: write error", tmp);
    }
    return SPH_OK;
}

int sph_table_write(const sph_table *t, const char *prefix, const sph_table_info *info, sph_error *err)
{
    static const char *const ext[3] = {".md", ".csv", ".tex"};
    static const sph_table_writer writer[3] = {sph_table_md, sph_table_csv, sph_table_tex};
    char path[3][4096], tmp[3][4100];
    size_t k;
    int rc;

    for (k = 0; k < 3; k++)
        if (snprintf(path[k], sizeof path[k], "%s%s", prefix, ext[k]) >= (int)sizeof path[k] ||
            snprintf(tmp[k], sizeof tmp[k], "%s.tmp", path[k]) >= (int)sizeof tmp[k])
            return sph_error_set(err, SPH_EUSAGE, "%s: output prefix too long", prefix);
    for (k = 0; k < 3; k++) {
        rc = sph_table_write_tmp(tmp[k], writer[k], t, info, err);
        if (rc) {
            while (k-- > 0)
                remove(tmp[k]);
            return rc;
        }
    }
    for (k = 0; k < 3; k++)
        if (rename(tmp[k], path[k]) != 0) {
            rc = sph_error_set(err, SPH_EIO, "%s: cannot rename to %s: %s", tmp[k], path[k], strerror(errno));
            for (; k < 3; k++)
                remove(tmp[k]);
            return rc;
        }
    return SPH_OK;
}
