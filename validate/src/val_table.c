/* sph_table's tables (val_table.h): reading the ladder rows, the per-(case, metric) tables with their
 * orders and fits, and the three writers (Markdown, CSV, LaTeX). Longer than 400 lines because the
 * three formats show the same table and share its layout code. */
#include "val_table.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_file.h"
#include "val_csv.h"
#include "val_report.h"

/* the input columns, in the order of the harness's header */
enum {
    VAL_TABLE_COL_CASE,
    VAL_TABLE_COL_METHOD,
    VAL_TABLE_COL_RES,
    VAL_TABLE_COL_H,
    VAL_TABLE_COL_METRIC,
    VAL_TABLE_COL_VALUE,
    VAL_TABLE_COL_WALL,
    VAL_TABLE_COL_NCOLS
};

static const char *const val_table_columns[VAL_TABLE_COL_NCOLS] = {"case",   "method", "resolution", "h",
                                                                   "metric", "value",  "wall_s"};

/* ---- reading the rows ---- */

static int val_table_cell_name(const val_csv *c, size_t r, int col, char *dst, size_t cap)
{
    int rc = val_csv_cell_text(c, r, col, dst, cap);
    if (!rc && dst[0] == '\0')
        rc = sph_error(SPH_EFORMAT, "%s:%d: column '%s' is empty", c->path, c->lines[r], c->names[col]);
    return rc;
}

static int val_table_cell_resolution(const val_csv *c, size_t r, int col, long *out)
{
    const char *s = val_csv_cell(c, r, (size_t)col);
    char *end;
    errno = 0;
    *out = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || errno || *out <= 0)
        return sph_error(SPH_EFORMAT,
                             "%s:%d: column 'resolution': '%s' is not a positive integer (particles or P2 nodes)",
                             c->path, c->lines[r], s);
    return SPH_OK;
}

static int val_table_cell_h(const val_csv *c, size_t r, int col, double *h)
{
    int rc = val_csv_cell_number(c, r, col, h);
    if (!rc && !(isfinite(*h) && *h > 0.0))
        rc = sph_error(SPH_EFORMAT, "%s:%d: column 'h': '%s': the grid spacing must be a number > 0",
                           c->path, c->lines[r], val_csv_cell(c, r, (size_t)col));
    return rc;
}

static int val_table_cell_value(const val_csv *c, size_t r, int col, double *v)
{
    int rc = val_csv_cell_number(c, r, col, v);
    if (!rc && *v < 0.0)
        rc = sph_error(SPH_EFORMAT, "%s:%d: column 'value': %s: an error is not negative", c->path,
                           c->lines[r], val_csv_cell(c, r, (size_t)col));
    return rc;
}

static int val_table_row_read(const val_csv *c, size_t r, const int *col, val_table_row *row)
{
    int rc;
    memset(row, 0, sizeof *row);
    row->line = c->lines[r];
    row->pair = NAN;
    rc = val_table_cell_name(c, r, col[VAL_TABLE_COL_CASE], row->case_name, sizeof row->case_name);
    if (!rc)
        rc = val_table_cell_name(c, r, col[VAL_TABLE_COL_METHOD], row->method, sizeof row->method);
    if (!rc)
        rc = val_table_cell_name(c, r, col[VAL_TABLE_COL_METRIC], row->metric, sizeof row->metric);
    if (!rc)
        rc = val_table_cell_resolution(c, r, col[VAL_TABLE_COL_RES], &row->resolution);
    if (!rc)
        rc = val_table_cell_h(c, r, col[VAL_TABLE_COL_H], &row->h);
    if (!rc)
        rc = val_table_cell_value(c, r, col[VAL_TABLE_COL_VALUE], &row->value);
    if (!rc)
        rc = val_csv_cell_number(c, r, col[VAL_TABLE_COL_WALL], &row->wall_s);
    return rc;
}

static int val_table_same_group(const val_table_row *a, const val_table_row *b)
{
    return strcmp(a->case_name, b->case_name) == 0 && strcmp(a->metric, b->metric) == 0;
}

static int val_table_same_series(const val_table_row *a, const val_table_row *b)
{
    return val_table_same_group(a, b) && strcmp(a->method, b->method) == 0;
}

/* case, metric, method, resolution, then the line: a duplicate follows its first occurrence */
static int val_table_row_cmp(const void *pa, const void *pb)
{
    const val_table_row *a = pa, *b = pb;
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

static int val_table_long_cmp(const void *pa, const void *pb)
{
    long a = *(const long *)pa, b = *(const long *)pb;
    return (a > b) - (a < b);
}

/* After sorting: no duplicate (case, method, resolution, metric); h decreasing as the resolution grows. */
static int val_table_check(const val_table *t)
{
    size_t i;
    for (i = 1; i < t->nrows; i++) {
        const val_table_row *a = &t->rows[i - 1], *b = &t->rows[i];
        if (!val_table_same_series(a, b))
            continue;
        if (a->resolution == b->resolution)
            return sph_error(SPH_EFORMAT,
                                 "%s:%d: duplicate row: case '%s', method '%s', resolution %ld, metric '%s' "
                                 "is already at line %d",
                                 t->path, b->line, b->case_name, b->method, b->resolution, b->metric, a->line);
        if (!(b->h < a->h))
            return sph_error(SPH_EFORMAT,
                                 "%s:%d: h = %g at resolution %ld is not smaller than h = %g at the coarser "
                                 "resolution %ld (line %d) of case '%s', method '%s', metric '%s'",
                                 t->path, b->line, b->h, b->resolution, a->h, a->resolution, a->line, b->case_name,
                                 b->method, b->metric);
    }
    return SPH_OK;
}

static int val_table_rows_read(const val_csv *c, val_table *t)
{
    int col[VAL_TABLE_COL_NCOLS], rc;
    size_t r;
    rc = val_csv_columns(c, val_table_columns, VAL_TABLE_COL_NCOLS, col);
    if (rc)
        return rc;
    if (c->nrows == 0)
        return sph_error(SPH_EEMPTY, "%s:%d: no data rows below the header", c->path, c->header_line);
    t->rows = calloc(c->nrows, sizeof *t->rows);
    if (!t->rows)
        return sph_error(SPH_ENOMEM, "%s: out of memory", c->path);
    for (r = 0; r < c->nrows; r++) {
        rc = val_table_row_read(c, r, col, &t->rows[r]);
        if (rc)
            return rc;
    }
    t->nrows = c->nrows;
    qsort(t->rows, t->nrows, sizeof *t->rows, val_table_row_cmp);
    return val_table_check(t);
}

/* ---- series, pair orders, fits, groups ---- */

/* The pair orders of the series' levels and its fit (val_order). */
static int val_table_series_fit(const val_table *t, val_table_series *s)
{
    val_table_row *r = &t->rows[s->first];
    double *h = malloc(s->n * sizeof *h), *e = malloc(s->n * sizeof *e), *pair = malloc(s->n * sizeof *pair);
    size_t i, *prev = malloc(s->n * sizeof *prev);
    int rc = SPH_ENOMEM;
    if (h && e && pair && prev) {
        for (i = 0; i < s->n; i++) {
            h[i] = r[i].h;
            e[i] = r[i].value;
        }
        val_order_pairs(h, e, s->n, pair, prev);
        for (i = 0; i < s->n; i++) {
            r[i].pair = pair[i];
            r[i].pair_resolution = prev[i] < s->n ? r[prev[i]].resolution : 0;
        }
        rc = val_order_fit_levels(h, e, s->n, &s->fit);
    }
    free(h);
    free(e);
    free(pair);
    free(prev);
    if (rc == SPH_ENOMEM)
        return sph_error(rc, "%s: out of memory", t->path);
    if (rc)
        return sph_error(rc, "%s: case '%s', metric '%s', method '%s': %s", t->path, r->case_name, r->metric,
                         r->method, sph_error_message());
    return SPH_OK;
}

static int val_table_series_build(val_table *t)
{
    size_t i, k = 0;
    int rc;
    t->nseries = 1;
    for (i = 1; i < t->nrows; i++)
        t->nseries += (size_t)!val_table_same_series(&t->rows[i - 1], &t->rows[i]);
    t->series = calloc(t->nseries, sizeof *t->series);
    if (!t->series)
        return sph_error(SPH_ENOMEM, "%s: out of memory", t->path);
    for (i = 0; i < t->nrows; i++) {
        if (i > 0 && !val_table_same_series(&t->rows[i - 1], &t->rows[i]))
            k++;
        if (t->series[k].n == 0)
            t->series[k].first = i;
        t->series[k].n++;
    }
    for (k = 0; k < t->nseries; k++) {
        rc = val_table_series_fit(t, &t->series[k]);
        if (rc)
            return rc;
    }
    return SPH_OK;
}

/* The union of the resolutions of the group's series into res (ascending, distinct); returns how many. */
static size_t val_table_group_res(const val_table *t, const val_table_group *g, long *res)
{
    const val_table_series *s0 = &t->series[g->first], *s1 = &t->series[g->first + g->n - 1];
    size_t i, n = 0, m = 0;
    for (i = s0->first; i < s1->first + s1->n; i++)
        res[n++] = t->rows[i].resolution;
    qsort(res, n, sizeof *res, val_table_long_cmp);
    for (i = 0; i < n; i++)
        if (m == 0 || res[i] != res[m - 1])
            res[m++] = res[i];
    return m;
}

static int val_table_groups_build(val_table *t)
{
    size_t i, k = 0, used = 0;
    t->ngroups = 1;
    for (i = 1; i < t->nseries; i++)
        t->ngroups += (size_t)!val_table_same_group(&t->rows[t->series[i - 1].first], &t->rows[t->series[i].first]);
    t->groups = calloc(t->ngroups, sizeof *t->groups);
    t->res = malloc(t->nrows * sizeof *t->res);
    if (!t->groups || !t->res)
        return sph_error(SPH_ENOMEM, "%s: out of memory", t->path);
    for (i = 0; i < t->nseries; i++) {
        if (i > 0 && !val_table_same_group(&t->rows[t->series[i - 1].first], &t->rows[t->series[i].first]))
            k++;
        if (t->groups[k].n == 0)
            t->groups[k].first = i;
        t->groups[k].n++;
    }
    for (k = 0; k < t->ngroups; k++) {
        t->groups[k].res = t->res + used;
        t->groups[k].nres = val_table_group_res(t, &t->groups[k], t->res + used);
        used += t->groups[k].nres;
    }
    return SPH_OK;
}

int val_table_read(const char *path, val_table **out)
{
    val_csv *c = NULL;
    val_table *t;
    int rc;

    *out = NULL;
    t = calloc(1, sizeof *t);
    if (!t || !(t->path = malloc(strlen(path) + 1))) {
        free(t);
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    }
    strcpy(t->path, path);
    rc = val_csv_read(path, &c);
    if (!rc)
        rc = val_table_rows_read(c, t);
    val_csv_free(c);
    if (!rc)
        rc = val_table_series_build(t);
    if (!rc)
        rc = val_table_groups_build(t);
    if (rc) {
        val_table_free(t);
        return rc;
    }
    *out = t;
    return SPH_OK;
}

void val_table_free(val_table *t)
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

int val_table_has_metric(const val_table *t, const char *metric)
{
    size_t i;
    for (i = 0; i < t->nrows; i++)
        if (strcmp(t->rows[i].metric, metric) == 0)
            return 1;
    return 0;
}

/* ---- --expected metric=order,... ---- */

static char *val_table_trim(char *s)
{
    char *e;
    while (*s == ' ')
        s++;
    e = s + strlen(s);
    while (e > s && e[-1] == ' ')
        *--e = '\0';
    return s;
}

static int val_table_expected_find(const val_table_expected *ex, const char *metric)
{
    size_t i;
    for (i = 0; i < ex->n; i++)
        if (strcmp(ex->metric[i], metric) == 0)
            return (int)i;
    return -1;
}

static int val_table_expected_item(const char *spec, const char *s, size_t len, val_table_expected *ex)
{
    char item[128], *eq, *name, *num, *end;
    double x;
    if (len >= sizeof item)
        return sph_error(SPH_EUSAGE, "--expected '%s': an entry is too long", spec);
    memcpy(item, s, len);
    item[len] = '\0';
    eq = strchr(item, '=');
    if (!eq)
        return sph_error(SPH_EUSAGE, "--expected '%s': '%s' is not metric=order", spec, item);
    *eq = '\0';
    name = val_table_trim(item);
    num = val_table_trim(eq + 1);
    if (*name == '\0' || strlen(name) >= sizeof ex->metric[0])
        return sph_error(SPH_EUSAGE, "--expected '%s': '%s' is not a metric name", spec, name);
    if (val_table_expected_find(ex, name) >= 0)
        return sph_error(SPH_EUSAGE, "--expected '%s': metric '%s' given twice", spec, name);
    if (ex->n == VAL_TABLE_MAX_EXPECTED)
        return sph_error(SPH_EUSAGE, "--expected '%s': more than %d metrics", spec, VAL_TABLE_MAX_EXPECTED);
    errno = 0;
    x = strtod(num, &end);
    if (*num == '\0' || *end != '\0' || errno || !isfinite(x))
        return sph_error(SPH_EUSAGE, "--expected '%s': order '%s' of metric '%s' is not a number", spec,
                             num, name);
    strcpy(ex->metric[ex->n], name);
    ex->order[ex->n++] = x;
    return SPH_OK;
}

int val_table_expected_parse(const char *spec, val_table_expected *ex)
{
    const char *p = spec;
    ex->n = 0;
    if (!spec)
        return SPH_OK;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        int rc = val_table_expected_item(spec, p, len, ex);
        if (rc)
            return rc;
        if (!comma)
            return SPH_OK;
        p = comma + 1;
    }
}

double val_table_expected_get(const val_table_expected *ex, const char *metric)
{
    int k = ex ? val_table_expected_find(ex, metric) : -1;
    return k < 0 ? NAN : ex->order[k];
}

/* ---- formatting ---- */

static const char *val_table_fmt(char *buf, size_t cap, double x, const char *fmt, const char *none)
{
    if (isfinite(x))
        snprintf(buf, cap, fmt, x);
    else
        snprintf(buf, cap, "%s", none);
    return buf;
}

/* The level of series s at resolution res, NULL if it has none. */
static const val_table_row *val_table_at(const val_table *t, const val_table_series *s, long res)
{
    size_t i;
    for (i = s->first; i < s->first + s->n; i++)
        if (t->rows[i].resolution == res)
            return &t->rows[i];
    return NULL;
}

static const val_table_row *val_table_series_row(const val_table *t, size_t series)
{
    return &t->rows[t->series[series].first];
}

static const char *val_table_levels_word(size_t n)
{
    return n == 1 ? "level" : "levels";
}

/* ---- PREFIX.md ---- */

static void val_table_md_cells(FILE *f, const val_table_row *r)
{
    char e[32], p[32], w[32];
    if (!r) {
        fputs("  |  |  |", f);
        return;
    }
    fprintf(f, " %s | %s | %s |", val_table_fmt(e, sizeof e, r->value, "%.3e", "-"),
            val_table_fmt(p, sizeof p, r->pair, "%.2f", "-"), val_table_fmt(w, sizeof w, r->wall_s, "%.3g", "-"));
}

/* "\xc2\xb1" is the plus-minus sign in UTF-8 */
static void val_table_md_fit(FILE *f, const val_table_series *s, const char *method, double expected)
{
    char b[2][32];
    fprintf(f, "- %s: slope %s", method, val_table_fmt(b[0], sizeof b[0], s->fit.slope, "%.2f", "-"));
    if (s->fit.n >= 2)
        fprintf(f, " \xc2\xb1 %s", val_table_fmt(b[1], sizeof b[1], s->fit.stderr_slope, "%.2f", "-"));
    fprintf(f, " (%zu %s)", s->fit.n, val_table_levels_word(s->fit.n));
    if (isfinite(expected))
        fprintf(f, ", expected %g", expected);
    fputc('\n', f);
}

static void val_table_md_group(FILE *f, const val_table *t, const val_table_group *g, const val_table_info *info)
{
    const val_table_row *r0 = val_table_series_row(t, g->first);
    size_t i, k;
    fprintf(f, "## Case `%s`, metric `%s`\n\n| resolution |", r0->case_name, r0->metric);
    for (k = g->first; k < g->first + g->n; k++) {
        const char *m = val_table_series_row(t, k)->method;
        fprintf(f, " %s %s | %s p | %s wall (s) |", m, r0->metric, m, m);
    }
    fputs("\n|--:|", f);
    for (k = 0; k < g->n; k++)
        fputs("--:|--:|--:|", f);
    fputc('\n', f);
    for (i = 0; i < g->nres; i++) {
        fprintf(f, "| %ld |", g->res[i]);
        for (k = g->first; k < g->first + g->n; k++)
            val_table_md_cells(f, val_table_at(t, &t->series[k], g->res[i]));
        fputc('\n', f);
    }
    fputc('\n', f);
    for (k = g->first; k < g->first + g->n; k++)
        val_table_md_fit(f, &t->series[k], val_table_series_row(t, k)->method,
                         val_table_expected_get(info->expected, r0->metric));
    fputc('\n', f);
}

static void val_table_md(FILE *f, const val_table *t, const val_table_info *info)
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
        val_table_md_group(f, t, &t->groups[k], info);
}

/* ---- PREFIX.csv ---- */

static void val_table_csv_level(FILE *f, const val_table_row *r)
{
    fprintf(f, "%s,%s,%s,level,%ld", r->case_name, r->metric, r->method, r->resolution);
    val_csv_put_number(f, r->h);
    val_csv_put_number(f, r->value);
    val_csv_put_number(f, r->pair);
    if (r->pair_resolution > 0)
        fprintf(f, ",%ld", r->pair_resolution);
    else
        fputc(',', f);
    val_csv_put_number(f, r->wall_s);
    fputs(",,,,,\n", f);
}

static void val_table_csv_fit(FILE *f, const val_table_row *r, const val_table_series *s, double expected)
{
    fprintf(f, "%s,%s,%s,fit,,,,,,", r->case_name, r->metric, r->method);
    val_csv_put_number(f, s->fit.slope);
    val_csv_put_number(f, s->fit.stderr_slope);
    val_csv_put_number(f, s->fit.intercept);
    fprintf(f, ",%zu", s->fit.n);
    val_csv_put_number(f, expected);
    fputc('\n', f);
}

static void val_table_csv(FILE *f, const val_table *t, const val_table_info *info)
{
    size_t k, i;
    fprintf(f, "# title: %s\n# input: %s\n# generated: %s\n# code_version: %s\n", info->title, t->path,
            info->generated, info->code_version);
    fputs("case,metric,method,kind,resolution,h,error,pair_order,pair_resolution,wall_s,slope,stderr,intercept,"
          "levels,expected_order\n", f);
    for (k = 0; k < t->nseries; k++) {
        const val_table_series *s = &t->series[k];
        for (i = s->first; i < s->first + s->n; i++)
            val_table_csv_level(f, &t->rows[i]);
        val_table_csv_fit(f, &t->rows[s->first], s,
                          val_table_expected_get(info->expected, t->rows[s->first].metric));
    }
}

/* ---- PREFIX.tex ---- */

static void val_table_tex_fixed(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "$%.2f$", x);
    else
        fputs("--", f);
}

static void val_table_tex_cells(FILE *f, const val_table_row *r)
{
    if (!r) {
        fputs(" & & &", f);
        return;
    }
    fputs(" & ", f);
    val_report_tex_num(f, r->value, "%.3e", "--");
    fputs(" & ", f);
    val_table_tex_fixed(f, r->pair);
    fputs(" & ", f);
    val_report_tex_num(f, r->wall_s, "%.3g", "--");
}

static void val_table_tex_head(FILE *f, const val_table *t, const val_table_group *g)
{
    const val_table_row *r0 = val_table_series_row(t, g->first);
    size_t k;
    fputs("\\begin{tabular}{r", f);
    for (k = 0; k < g->n; k++)
        fputs("rrr", f);
    fputs("}\n\\toprule\n", f);
    for (k = g->first; k < g->first + g->n; k++) {
        fputs(" & \\multicolumn{3}{c}{", f);
        val_report_tex_str(f, val_table_series_row(t, k)->method);
        fputc('}', f);
    }
    fputs(" \\\\\n", f);
    for (k = 0; k < g->n; k++)
        fprintf(f, "\\cmidrule(lr){%zu-%zu}", 2 + 3 * k, 4 + 3 * k);
    fputs("\n$N$", f);
    for (k = 0; k < g->n; k++) {
        fputs(" & ", f);
        val_report_tex_str(f, r0->metric);
        fputs(" & $p$ & wall (s)", f);
    }
    fputs(" \\\\\n\\midrule\n", f);
}

static void val_table_tex_fit(FILE *f, const val_table_series *s, const char *method, double expected)
{
    val_report_tex_str(f, method);
    fputs(": slope ", f);
    if (s->fit.n >= 2 && isfinite(s->fit.stderr_slope))
        fprintf(f, "$%.2f \\pm %.2f$", s->fit.slope, s->fit.stderr_slope);
    else if (s->fit.n >= 2)
        fprintf(f, "$%.2f \\pm{}$ --", s->fit.slope);
    else
        fputs("--", f);
    fprintf(f, " (%zu %s)", s->fit.n, val_table_levels_word(s->fit.n));
    if (isfinite(expected))
        fprintf(f, ", expected %g", expected);
    fputs("\\par\n", f);
}

static void val_table_tex_group(FILE *f, const val_table *t, const val_table_group *g, const val_table_info *info)
{
    const val_table_row *r0 = val_table_series_row(t, g->first);
    size_t i, k;
    fputs("\\begin{table}[htbp]\n\\centering\n\\caption{", f);
    val_report_tex_str(f, info->title);
    fputs(": case ", f);
    val_report_tex_str(f, r0->case_name);
    fputs(", metric ", f);
    val_report_tex_str(f, r0->metric);
    fputs("}\n", f);
    val_table_tex_head(f, t, g);
    for (i = 0; i < g->nres; i++) {
        fprintf(f, "%ld", g->res[i]);
        for (k = g->first; k < g->first + g->n; k++)
            val_table_tex_cells(f, val_table_at(t, &t->series[k], g->res[i]));
        fputs(" \\\\\n", f);
    }
    fputs("\\bottomrule\n\\end{tabular}\n\n\\smallskip\n{\\footnotesize\n", f);
    for (k = g->first; k < g->first + g->n; k++)
        val_table_tex_fit(f, &t->series[k], val_table_series_row(t, k)->method,
                          val_table_expected_get(info->expected, r0->metric));
    fputs("}\n\\end{table}\n\n", f);
}

static void val_table_tex(FILE *f, const val_table *t, const val_table_info *info)
{
    size_t k;
    fputs("% sphsolid convergence tables (sph_table); needs \\usepackage{booktabs}\n", f);
    fprintf(f, "%% input: %s\n%% generated: %s, code version %s\n", t->path, info->generated, info->code_version);
    for (k = 0; k < t->ngroups; k++)
        val_table_tex_group(f, t, &t->groups[k], info);
}

/* ---- writing the three files ---- */

typedef void (*val_table_writer)(FILE *f, const val_table *t, const val_table_info *info);

int val_table_write(const val_table *t, const char *prefix, const val_table_info *info)
{
    static const char *const ext[3] = {".md", ".csv", ".tex"};
    static const val_table_writer writer[3] = {val_table_md, val_table_csv, val_table_tex};
    char path[3][4096];
    FILE *f[3] = {NULL, NULL, NULL};
    size_t k;
    int rc = SPH_OK;

    /* all three files or none: every temporary file is opened before any is renamed */
    for (k = 0; k < 3 && !rc; k++)
        if (snprintf(path[k], sizeof path[k], "%s%s", prefix, ext[k]) >= (int)sizeof path[k])
            rc = sph_error(SPH_EUSAGE, "%s: output prefix too long", prefix);
        else if (!(f[k] = sph_file_open(path[k])))
            rc = SPH_EIO;
    for (k = 0; k < 3 && f[k]; k++) {
        int rc2;
        if (!rc)
            writer[k](f[k], t, info);
        rc2 = sph_file_commit(f[k], path[k], !rc);
        rc = rc ? rc : rc2;
    }
    return rc;
}
