/* mkdir (POSIX): a directory in the way of a temporary file makes a write fail half-way. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "val_table.h"

#define TEST_FILES_DIR VAL_TEST_TMPDIR
#include "test_files.h"

/* Inputs are written with "%.17g" (exact); an order is a ratio of two logarithms of O(1). */
#define TOL_ROUND 1e-12
/* Values read back from the "%.9e" text of the output CSV. */
#define TOL_TEXT 1e-8

static const char *const header = "case,method,resolution,h,metric,value,wall_s\n";

static void write_rows(const char *name, const char *body)
{
    char text[8192];
    snprintf(text, sizeof text, "%s%s", header, body);
    write_file(name, text);
}

static val_table *read_ok(const char *name)
{
    val_table *t = NULL;
    sph_error_clear();
    if (val_table_read(path_of(name), &t) != SPH_OK)
        fail_msg("%s", sph_error_message());
    return t;
}

static void write_ok(const val_table *t, const char *prefix, const char *title, const val_table_expected *ex)
{
    val_table_info info;
    info.title = title;
    info.generated = "2000-01-01T00:00:00Z";
    info.code_version = "test-version";
    info.expected = ex;
    sph_error_clear();
    if (val_table_write(t, path_of(prefix), &info) != SPH_OK)
        fail_msg("%s", sph_error_message());
}

static const val_table_series *find_series(const val_table *t, const char *case_name, const char *metric,
                                           const char *method)
{
    size_t k;
    for (k = 0; k < t->nseries; k++) {
        const val_table_row *r = &t->rows[t->series[k].first];
        if (!strcmp(r->case_name, case_name) && !strcmp(r->metric, metric) && !strcmp(r->method, method))
            return &t->series[k];
    }
    fail_msg("no series %s / %s / %s", case_name, metric, method);
    return NULL;
}

/* The first line of the file that starts with prefix, without its newline ("" if none). */
static const char *line_of(const char *name, const char *prefix)
{
    static char line[4096];
    FILE *f = fopen(path_of(name), "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f))
        if (strncmp(line, prefix, strlen(prefix)) == 0) {
            line[strcspn(line, "\n")] = '\0';
            fclose(f);
            return line;
        }
    fclose(f);
    line[0] = '\0';
    return line;
}

#define assert_line(name, prefix, want) assert_line_impl((name), (prefix), (want), __FILE__, __LINE__)
static void assert_line_impl(const char *name, const char *prefix, const char *want, const char *file, int line)
{
    const char *got = line_of(name, prefix);
    if (strcmp(got, want) != 0)
        fail_msg("%s:%d: %s: line \"%s\", expected \"%s\"", file, line, name, got, want);
}

/* Field k (0-based) of a CSV line, as a number (NaN if empty). */
static double csv_field(const char *line, int k)
{
    const char *p = line;
    for (; k > 0 && p; k--) {
        p = strchr(p, ',');
        if (p)
            p++;
    }
    assert_non_null(p);
    return (*p == ',' || *p == '\0') ? NAN : strtod(p, NULL);
}

static int file_exists(const char *name)
{
    FILE *f = fopen(path_of(name), "r");
    if (f)
        fclose(f);
    return f != NULL;
}

static void assert_contains(const char *hay, const char *needle)
{
    if (!strstr(hay, needle))
        fail_msg("message \"%s\" does not contain \"%s\"", hay, needle);
}

/* Lines (not % comments) of a LaTeX file with a _ or % not preceded by a backslash. */
static int count_unescaped(const char *name)
{
    FILE *f = fopen(path_of(name), "r");
    char line[4096];
    int n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        const char *p;
        if (line[0] == '%')
            continue;
        for (p = line; *p; p++)
            if ((*p == '_' || *p == '%') && (p == line || p[-1] != '\\')) {
                n++;
                break;
            }
    }
    fclose(f);
    return n;
}

/* h_i = 0.1 / 2^i, resolution (1/h + 1)^2 */
static double h_of(int i)
{
    return 0.1 / pow(2.0, i);
}

static long res_of(int i)
{
    long m = lround(1.0 / h_of(i)) + 1;
    return m * m;
}

/* e = C h^2 over 4 levels, rows out of order: pair orders 2 to rounding, slope 2, stderr rounding. */
static void test_exact_order(void **state)
{
    static const int order[4] = {3, 0, 2, 1};
    char body[2048], *b = body;
    double h[4], e[4];
    const val_table_series *s;
    val_order_fit fit;
    val_table *t;
    int i;
    (void)state;
    for (i = 0; i < 4; i++) {
        int k = order[i];
        b += sprintf(b, "conv,SPH corrected,%ld,%.17g,e_u,%.17g,%g\n", res_of(k), h_of(k),
                     3.0 * h_of(k) * h_of(k), 1.5 * (k + 1));
    }
    write_rows("exact.csv", body);
    t = read_ok("exact.csv");
    assert_int_equal(t->ngroups, 1);
    assert_int_equal(t->nseries, 1);
    s = find_series(t, "conv", "e_u", "SPH corrected");
    assert_int_equal(s->n, 4);
    for (i = 0; i < 4; i++) {
        const val_table_row *r = &t->rows[s->first + (size_t)i];
        assert_int_equal(r->resolution, res_of(i));
        if (i == 0) {
            assert_true(isnan(r->pair));
            assert_int_equal(r->pair_resolution, 0);
        } else {
            assert_near(r->pair, 2.0, TOL_ROUND);
            assert_int_equal(r->pair_resolution, res_of(i - 1));
        }
        h[i] = r->h;
        e[i] = r->value;
    }
    assert_int_equal(s->fit.n, 4);
    assert_near(s->fit.slope, 2.0, TOL_ROUND);
    assert_true(s->fit.stderr_slope < 1e-10);
    /* the library function on the same levels */
    sph_error_clear();
    assert_int_equal(val_order_fit_levels(h, e, 4, &fit), SPH_OK);
    assert_int_equal(fit.n, 4);
    assert_near(fit.slope, 2.0, TOL_ROUND);
    assert_near(fit.intercept, log(3.0), 1e-11);
    assert_true(fit.stderr_slope < 1e-10);
    /* two levels: the slope is the pair order, no standard error */
    assert_int_equal(val_order_fit_levels(h, e, 2, &fit), SPH_OK);
    assert_int_equal(fit.n, 2);
    assert_near(fit.slope, 2.0, TOL_ROUND);
    assert_true(isnan(fit.stderr_slope));
    /* one level: no fit */
    assert_int_equal(val_order_fit_levels(h, e, 1, &fit), SPH_OK);
    assert_int_equal(fit.n, 1);
    assert_true(isnan(fit.slope));
    val_table_free(t);
}

/* Standard error of the slope of y = a + b x by the closed form of simple linear regression:
   b = Sxy / Sxx, s^2 = sum (y - a - b x)^2 / (n - 2), se(b) = sqrt(s^2 / Sxx). */
static void closed_form(const double *x, const double *y, int n, double *slope, double *se, double *icpt)
{
    double mx = 0, my = 0, sxx = 0, sxy = 0, sse = 0, a, b;
    int i;
    for (i = 0; i < n; i++) {
        mx += x[i] / n;
        my += y[i] / n;
    }
    for (i = 0; i < n; i++) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
    }
    b = sxy / sxx;
    a = my - b * mx;
    for (i = 0; i < n; i++)
        sse += (y[i] - a - b * x[i]) * (y[i] - a - b * x[i]);
    *slope = b;
    *se = sqrt(sse / (n - 2) / sxx);
    *icpt = a;
}

/* e = C h^2 (1 + 0.1 (-1)^i): GSL's standard error equals the closed form, also with junk entries
   skipped, and the .md / .csv show it. */
static void test_noise_stderr(void **state)
{
    enum { N = 4 };
    double h[N], e[N], x[N], y[N], b, se, a, hj[N + 5], ej[N + 5];
    char body[2048], *p = body, want[256];
    const val_table_series *s;
    val_table_expected ex;
    val_order_fit fit;
    val_table *t;
    const char *line;
    int i, k;
    (void)state;
    for (i = 0; i < N; i++) {
        h[i] = h_of(i);
        e[i] = 0.7 * h[i] * h[i] * (1.0 + 0.1 * (i % 2 ? -1.0 : 1.0));
        x[i] = log(h[i]);
        y[i] = log(e[i]);
    }
    closed_form(x, y, N, &b, &se, &a);
    assert_true(se > 0.01); /* the noise is visible: this is not a rounding-level check */
    sph_error_clear();
    assert_int_equal(val_order_fit_levels(h, e, N, &fit), SPH_OK);
    assert_int_equal(fit.n, N);
    assert_near(fit.slope, b, TOL_ROUND);
    assert_near(fit.stderr_slope, se, TOL_ROUND);
    assert_near(fit.intercept, a, 1e-11);
    /* NaN, infinite, zero and negative entries are skipped */
    {
        static const double jh[5] = {0.3, 0.2, NAN, 0.0, 0.15}, je[5] = {NAN, INFINITY, 1.0, 1.0, -1.0};
        for (i = 0, k = 0; i < N + 5; i++) {
            if (i % 2 == 0 && k < N) {
                hj[i] = h[k];
                ej[i] = e[k++];
            } else {
                hj[i] = jh[i - k];
                ej[i] = je[i - k];
            }
        }
        assert_int_equal(k, N);
    }
    assert_int_equal(val_order_fit_levels(hj, ej, N + 5, &fit), SPH_OK);
    assert_int_equal(fit.n, N);
    assert_near(fit.slope, b, TOL_ROUND);
    assert_near(fit.stderr_slope, se, TOL_ROUND);
    /* through the files */
    for (i = 0; i < N; i++)
        p += sprintf(p, "conv,SPH corrected,%ld,%.17g,es_l2,%.17g,\n", res_of(i), h[i], e[i]);
    write_rows("noise.csv", body);
    t = read_ok("noise.csv");
    s = find_series(t, "conv", "es_l2", "SPH corrected");
    assert_near(s->fit.stderr_slope, se, TOL_ROUND);
    assert_int_equal(val_table_expected_parse("es_l2=2", &ex), SPH_OK);
    write_ok(t, "noise", "Noise", &ex);
    snprintf(want, sizeof want, "- SPH corrected: slope %.2f \xc2\xb1 %.2f (4 levels), expected 2", b, se);
    assert_line("noise.md", "- SPH corrected:", want);
    line = line_of("noise.csv", "conv,es_l2,SPH corrected,fit,,,,,,");
    assert_true(line[0] != '\0');
    assert_near(csv_field(line, 10), b, TOL_TEXT);
    assert_near(csv_field(line, 11), se, TOL_TEXT);
    assert_near(csv_field(line, 12), a, TOL_TEXT * fabs(a));
    assert_near(csv_field(line, 13), 4, 0);
    assert_near(csv_field(line, 14), 2, 0);
    /* wall_s empty: "-" in the table */
    snprintf(want, sizeof want, "| %ld | %.3e | - | - |", res_of(0), e[0]);
    assert_line("noise.md", "| 121 |", want);
    val_table_free(t);
}

/* A failed run (nan) and a missing value: "-" in the table, empty in the CSV, left out of the fit; the
   next level's order is against the last finite one. */
static void test_nan_row_left_out(void **state)
{
    char body[2048], *p = body, want[256];
    const val_table_series *s;
    double h[3], e[3];
    val_order_fit fit;
    val_table *t;
    int i;
    (void)state;
    for (i = 0; i < 5; i++) {
        if (i == 2)
            p += sprintf(p, "conv,SPH corrected,%ld,%.17g,e_u,nan,2.5\n", res_of(i), h_of(i));
        else if (i == 4)
            p += sprintf(p, "conv,SPH corrected,%ld,%.17g,e_u,,\n", res_of(i), h_of(i));
        else
            p += sprintf(p, "conv,SPH corrected,%ld,%.17g,e_u,%.17g,1\n", res_of(i), h_of(i),
                         (1.0 + 0.1 * i) * h_of(i) * h_of(i));
    }
    write_rows("nan.csv", body);
    t = read_ok("nan.csv");
    s = find_series(t, "conv", "e_u", "SPH corrected");
    assert_int_equal(s->n, 5);
    assert_int_equal(s->fit.n, 3);
    for (i = 0; i < 3; i++) {
        int k = i == 2 ? 3 : i;
        h[i] = h_of(k);
        e[i] = (1.0 + 0.1 * k) * h_of(k) * h_of(k);
    }
    sph_error_clear();
    assert_int_equal(val_order_fit_levels(h, e, 3, &fit), SPH_OK);
    assert_near(s->fit.slope, fit.slope, TOL_ROUND);
    assert_near(s->fit.stderr_slope, fit.stderr_slope, TOL_ROUND);
    assert_true(isnan(t->rows[s->first + 2].pair));
    assert_int_equal(t->rows[s->first + 3].pair_resolution, res_of(1));
    assert_near(t->rows[s->first + 3].pair, log(e[1] / e[2]) / log(h[1] / h[2]), TOL_ROUND);
    write_ok(t, "nan", "NaN", NULL);
    assert_line("nan.md", "| 1681 |", "| 1681 | - | - | 2.5 |");
    assert_line("nan.md", "| 25921 |", "| 25921 | - | - | - |");
    snprintf(want, sizeof want, "- SPH corrected: slope %.2f \xc2\xb1 %.2f (3 levels)", fit.slope, fit.stderr_slope);
    assert_line("nan.md", "- SPH corrected:", want);
    assert_line("nan.csv", "conv,e_u,SPH corrected,level,1681,",
                "conv,e_u,SPH corrected,level,1681,2.500000000e-02,,,,2.500000000e+00,,,,,");
    snprintf(want, sizeof want, "conv,e_u,SPH corrected,level,6561,1.250000000e-02,%.9e,%.9e,441,1.000000000e+00,,,,,",
             e[2], log(e[1] / e[2]) / log(h[1] / h[2]));
    assert_line("nan.csv", "conv,e_u,SPH corrected,level,6561,", want);
    assert_line("nan.csv", "case,", "case,metric,method,kind,resolution,h,error,pair_order,pair_resolution,wall_s,"
                                    "slope,stderr,intercept,levels,expected_order");
    val_table_free(t);
}

/* SPH at 441, 1681, 6561 particles (h = 1/20, 1/40, 1/80), FEM P2 at 289, 1089, 1681, 4225 nodes
   (h = 1/16, 1/32, 1/40, 1/64): one row per resolution of the union, empty cells where a method has none. */
static void test_methods_side_by_side(void **state)
{
    static const long val_n[3] = {441, 1681, 6561}, fem_n[4] = {289, 1089, 1681, 4225};
    static const double val_h[3] = {1.0 / 20, 1.0 / 40, 1.0 / 80}, fem_h[4] = {1.0 / 16, 1.0 / 32, 1.0 / 40, 1.0 / 64};
    static const double val_w[3] = {1.5, 6, 24}, fem_w[4] = {0.1, 0.4, 0.75, 3};
    char body[4096], *p = body;
    val_table *t;
    int i;
    (void)state;
    for (i = 3; i-- > 0;)
        p += sprintf(p, "conv,SPH corrected,%ld,%.17g,e_u,%.17g,%g\n", val_n[i], val_h[i], 2 * val_h[i] * val_h[i],
                     val_w[i]);
    for (i = 0; i < 4; i++)
        p += sprintf(p, "conv,FEM P2 newmark,%ld,%.17g,e_u,%.17g,%g\n", fem_n[i], fem_h[i],
                     2 * fem_h[i] * fem_h[i] * fem_h[i], fem_w[i]);
    write_rows("side.csv", body);
    t = read_ok("side.csv");
    assert_int_equal(t->ngroups, 1);
    assert_int_equal(t->groups[0].nres, 6);
    write_ok(t, "side", "Side by side", NULL);
    assert_line("side.md", "# ", "# Side by side");
    assert_line("side.md", "- Input:", "- Input: `" VAL_TEST_TMPDIR "/side.csv`");
    assert_line("side.md", "- Generated:", "- Generated: 2000-01-01T00:00:00Z");
    assert_line("side.md", "- Code version:", "- Code version: `test-version`");
    assert_line("side.md", "| resolution |",
                "| resolution | FEM P2 newmark e_u | FEM P2 newmark p | FEM P2 newmark wall (s) "
                "| SPH corrected e_u | SPH corrected p | SPH corrected wall (s) |");
    assert_line("side.md", "| 289 |", "| 289 | 4.883e-04 | - | 0.1 |  |  |  |");
    assert_line("side.md", "| 441 |", "| 441 |  |  |  | 5.000e-03 | - | 1.5 |");
    assert_line("side.md", "| 1089 |", "| 1089 | 6.104e-05 | 3.00 | 0.4 |  |  |  |");
    assert_line("side.md", "| 1681 |", "| 1681 | 3.125e-05 | 3.00 | 0.75 | 1.250e-03 | 2.00 | 6 |");
    assert_line("side.md", "| 4225 |", "| 4225 | 7.629e-06 | 3.00 | 3 |  |  |  |");
    assert_line("side.md", "| 6561 |", "| 6561 |  |  |  | 3.125e-04 | 2.00 | 24 |");
    assert_line("side.md", "- FEM", "- FEM P2 newmark: slope 3.00 \xc2\xb1 0.00 (4 levels)");
    assert_line("side.md", "- SPH", "- SPH corrected: slope 2.00 \xc2\xb1 0.00 (3 levels)");
    assert_int_equal(count_prefix("side.md", "## Case `conv`, metric `e_u`"), 1);
    val_table_free(t);
}

/* The same (case, method, resolution, metric) twice: an error naming both lines. */
static void test_duplicate_row(void **state)
{
    val_table *t = NULL;
    (void)state;
    write_file("dup.csv", "# written by a test\ncase,method,resolution,h,metric,value,wall_s\n"
                          "conv,SPH corrected,441,0.05,e_u,1e-3,1\n"
                          "conv,SPH corrected,441,0.05,e_sigma,1e-2,1\n"
                          "conv,SPH standard,441,0.05,e_u,2e-3,1\n"
                          "conv,SPH corrected,1681,0.025,e_u,2.5e-4,4\n"
                          "conv,SPH corrected,441,0.05,e_u,1.1e-3,1\n");
    sph_error_clear();
    assert_int_equal(val_table_read(path_of("dup.csv"), &t), SPH_EFORMAT);
    assert_null(t);
    assert_contains(sph_error_message(), "dup.csv:7: duplicate row");
    assert_contains(sph_error_message(), "resolution 441");
    assert_contains(sph_error_message(), "already at line 3");
}

/* The other input errors name the file and line (and are the codes main maps to exit 1 or 3). */
static void test_input_errors(void **state)
{
    static const struct {
        const char *text, *code_name, *msg;
        int code;
    } cases[] = {
        {"case,method,resolution,h,metric,value\nconv,SPH,441,0.05,e_u,1\n", "missing", ":1: missing column 'wall_s'",
         SPH_ECOLUMN},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,0.05,e_u,1,1\nconv,SPH,16x1,0.025,e_u,1,1\n",
         "resolution", ":3: column 'resolution': '16x1'", SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,0,e_u,1,1\n", "h zero", ":2: column 'h': '0'",
         SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,-0.1,e_u,1,1\n", "h negative",
         ":2: column 'h': '-0.1'", SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,,e_u,1,1\n", "h empty", ":2: column 'h': ''",
         SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,abc,e_u,1,1\n", "h text",
         ":2: column 'h': 'abc' is not a number", SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,0.05,e_u,x,1\n", "value",
         ":2: column 'value': 'x' is not a number", SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\nconv,SPH,441,0.05,e_u,1,1\nconv,SPH,1681,0.05,e_u,1,1\n",
         "h not decreasing", ":3: h = 0.05 at resolution 1681 is not smaller", SPH_EFORMAT},
        {"case,method,resolution,h,metric,value,wall_s\n", "no rows", ":1: no data rows", SPH_EEMPTY},
    };
    val_table *t = NULL;
    size_t k;
    int rc;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        write_file("bad.csv", cases[k].text);
        sph_error_clear();
        rc = val_table_read(path_of("bad.csv"), &t);
        if (rc != cases[k].code)
            fail_msg("%s: code %s, message \"%s\"", cases[k].code_name, sph_error_name(rc), sph_error_message());
        assert_null(t);
        assert_contains(sph_error_message(), "bad.csv");
        assert_contains(sph_error_message(), cases[k].msg);
    }
    assert_int_equal(val_table_read(path_of("no-such-file.csv"), &t), SPH_EIO);
    assert_contains(sph_error_message(), "no-such-file.csv");
}

static void test_expected_parse(void **state)
{
    static const char *const bad[] = {"e_u", "e_u=", "e_u=two", "e_u=2,e_u=3", "=2", "e_u=2,,"};
    val_table_expected ex;
    size_t k;
    (void)state;
    sph_error_clear();
    assert_int_equal(val_table_expected_parse("e_u=2, e_sigma = 1.5", &ex), SPH_OK);
    assert_int_equal(ex.n, 2);
    assert_near(val_table_expected_get(&ex, "e_u"), 2.0, 0);
    assert_near(val_table_expected_get(&ex, "e_sigma"), 1.5, 0);
    assert_true(isnan(val_table_expected_get(&ex, "eu_max")));
    assert_true(isnan(val_table_expected_get(NULL, "e_u")));
    assert_int_equal(val_table_expected_parse(NULL, &ex), SPH_OK);
    assert_int_equal(ex.n, 0);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        if (val_table_expected_parse(bad[k], &ex) != SPH_EUSAGE)
            fail_msg("--expected '%s' accepted", bad[k]);
        assert_contains(sph_error_message(), "--expected");
    }
}

/* LaTeX: booktabs rules around each table; _ and % escaped everywhere outside the comments. */
static void test_latex(void **state)
{
    char body[2048], *p = body;
    val_table *t;
    int i;
    (void)state;
    for (i = 0; i < 3; i++) {
        p += sprintf(p, "cant_beam,SPH corrected,%ld,%.17g,eu_l2,%.17g,%g\n", res_of(i), h_of(i),
                     h_of(i) * h_of(i), 10.0 * (i + 1));
        p += sprintf(p, "cant_beam,SPH corrected,%ld,%.17g,es_max,%.17g,%g\n", res_of(i), h_of(i), h_of(i),
                     10.0 * (i + 1));
    }
    write_rows("latex.csv", body);
    t = read_ok("latex.csv");
    assert_int_equal(t->ngroups, 2);
    write_ok(t, "latex", "Errors in % of the peak", NULL);
    assert_int_equal(count_prefix("latex.tex", "\\toprule"), 2);
    assert_int_equal(count_prefix("latex.tex", "\\midrule"), 2);
    assert_int_equal(count_prefix("latex.tex", "\\bottomrule"), 2);
    assert_int_equal(count_prefix("latex.tex", "\\begin{tabular}{rrrr}"), 2);
    assert_int_equal(
        count_substr("latex.tex", "\\caption{Errors in \\% of the peak: case cant\\_beam, metric eu\\_l2}"), 1);
    assert_int_equal(count_substr("latex.tex", "metric es\\_max}"), 1);
    assert_int_equal(count_unescaped("latex.tex"), 0);
    /* a row: resolution, error as a power of ten, pair order, wall time */
    assert_int_equal(count_prefix("latex.tex", "441 & $2.500\\times10^{-3}$ & $2.00$ & 20 \\\\"), 1);
    assert_int_equal(count_prefix("latex.tex", "121 & $1.000\\times10^{-2}$ & -- & 10 \\\\"), 1);
    assert_int_equal(count_prefix("latex.tex", "SPH corrected: slope $2.00 \\pm 0.00$ (3 levels)\\par"), 1);
    assert_int_equal(count_prefix("latex.tex", "SPH corrected: slope $1.00 \\pm 0.00$ (3 levels)\\par"), 1);
    val_table_free(t);
}

/* The three files appear complete or not at all: no .tmp left, a failure leaves the previous files. */
static void test_atomic_write(void **state)
{
    static const char *const ext[3] = {".md", ".csv", ".tex"};
    char name[256];
    val_table_info info;
    val_table *t;
    int k;
    (void)state;
    write_rows("atomic.csv", "conv,SPH corrected,441,0.05,e_u,1e-3,1\nconv,SPH corrected,1681,0.025,e_u,2.5e-4,4\n");
    t = read_ok("atomic.csv");
    write_ok(t, "atomic", "First", NULL);
    write_ok(t, "atomic", "Second", NULL); /* over existing files */
    for (k = 0; k < 3; k++) {
        snprintf(name, sizeof name, "atomic%s", ext[k]);
        assert_true(file_exists(name));
        snprintf(name, sizeof name, "atomic%s.tmp", ext[k]);
        assert_false(file_exists(name));
    }
    assert_int_equal(count_prefix("atomic.md", "# Second"), 1);
    /* a directory in the way of the last temporary file: nothing is replaced, nothing left behind */
    mkdir(path_of("atomic.tex.tmp"), 0755);
    info.title = "Third";
    info.generated = "2000-01-01T00:00:00Z";
    info.code_version = "test-version";
    info.expected = NULL;
    sph_error_clear();
    assert_int_equal(val_table_write(t, path_of("atomic"), &info), SPH_EIO);
    assert_contains(sph_error_message(), "atomic.tex.tmp");
    assert_int_equal(count_prefix("atomic.md", "# Second"), 1);
    assert_false(file_exists("atomic.md.tmp"));
    assert_false(file_exists("atomic.csv.tmp"));
    assert_int_equal(remove(path_of("atomic.tex.tmp")), 0);
    /* an output directory that does not exist: an I/O error, no file */
    assert_int_equal(val_table_write(t, path_of("no-such-dir/conv"), &info), SPH_EIO);
    assert_contains(sph_error_message(), "no-such-dir/conv.md.tmp");
    assert_false(file_exists("no-such-dir/conv.md"));
    val_table_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_order),     cmocka_unit_test(test_noise_stderr),
        cmocka_unit_test(test_nan_row_left_out), cmocka_unit_test(test_methods_side_by_side),
        cmocka_unit_test(test_duplicate_row),   cmocka_unit_test(test_input_errors),
        cmocka_unit_test(test_expected_parse),  cmocka_unit_test(test_latex),
        cmocka_unit_test(test_atomic_write),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("sph_table", tests, NULL, NULL);
}
