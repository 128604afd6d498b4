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

#include "val_order.h"
#include "val_report.h"
#include "val_rows.h"

/* Values pass through "%.9e" text in the rows and data files: 1e-8 relative covers that rounding. */
#define TOL_TEXT 1e-8


static char dir[1024];
#define TEST_FILES_DIR dir
#include "test_files.h"



/* K + U = 1 - 0.01 t, D = 0.01 t except 2e-3 missing at t = 0.5: balance 2e-3 there, drift 0.01 t */
static void write_energy_series(const char *name, double scale)
{
    FILE *f = fopen(path_of(name), "w");
    int i;
    assert_non_null(f);
    fputs("# method: sph\nt,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,hg\n", f);
    for (i = 0; i <= 10; i++) {
        double t = 0.1 * i, e = 1.0 - 0.01 * t;
        double d = 0.01 * t - (i == 5 ? 2e-3 : 0.0);
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,0,%.17g,0,%.17g,%.17g,%.17g,0,%.17g,0\n", t, scale * sin(t),
                scale * t * t, scale * cos(t), scale * 0.5 * t, 0.5 * e, 0.5 * e, d, e);
    }
    fclose(f);
}

static double dx_of(long n)
{
    return val_order_dx(1.0, 1.0, (double)n);
}

/* e_u = 2 dx^2 and e_sigma = 3 dx over 441, 1681, 6561 particles, corrected and standard. */
static void write_rows_of(const char *case_name, const char *name, long n, const char *kernel)
{
    val_row r[2];
    FILE *f = fopen(path_of(name), "w");
    double dx = dx_of(n), scale = strcmp(kernel, "standard") == 0 ? 10.0 : 1.0;
    int k;
    assert_non_null(f);
    for (k = 0; k < 2; k++) {
        val_rows_init(&r[k]);
        strcpy(r[k].case_name, case_name);
        r[k].particles = n;
        strcpy(r[k].kernel, kernel);
        strcpy(r[k].reference, "gold");
        r[k].ref_err = 1e-6;
    }
    strcpy(r[0].metric, "e_u");
    r[0].value = scale * 2.0 * dx * dx;
    r[0].threshold = 0.004;
    strcpy(r[1].metric, "e_sigma");
    r[1].value = scale * 3.0 * dx;
    for (k = 0; k < 2; k++)
        r[k].verdict = val_verdict_decide(r[k].value, r[k].threshold, r[k].ref_err, 1, scale > 1.0);
    assert_int_equal(val_csv_write_records(f, &val_rows_record, r, 2), SPH_OK);
    fclose(f);
}

static void write_rows(const char *name, long n, const char *kernel)
{
    write_rows_of("conv", name, n, kernel);
}


/* column col (0-based) of the data rows of block b (0-based) */


static val_report rep;

static int setup(void **state)
{
    static const long ns[3] = {441, 1681, 6561};
    char manifest[8192], *m = manifest;
    int i, k;
    (void)state;
    snprintf(dir, sizeof dir, "%s/report", VAL_TEST_TMPDIR);
    write_file("conv.ini", "[case]\nname = conv\n[geometry]\nW = 1\nH = 1\n[time]\nend = 1\noutput = 0.1\n"
                           "[thresholds]\ne_u = 0.004\nexpect_fail = standard\n" VAL_TEST_CASE_REST);
    write_energy_series("sph-441-corrected.csv", 1.1);
    write_energy_series("sph-441-standard.csv", 1.5);
    write_energy_series("gold.csv", 1.0);
    m += sprintf(m, "suite\tconv\ncase\tconv\t%s\ngold\tconv\t%s\n", path_of("conv.ini"), path_of("gold.csv"));
    m += sprintf(m, "sph\tconv\t441\tcorrected\t%s\n", path_of("sph-441-corrected.csv"));
    m += sprintf(m, "sph\tconv\t441\tstandard\t%s\n", path_of("sph-441-standard.csv"));
    for (i = 0; i < 3; i++)
        for (k = 0; k < 2; k++) {
            const char *kern = k ? "standard" : "corrected";
            char name[64];
            snprintf(name, sizeof name, "rows-%ld-%s.csv", ns[i], kern);
            write_rows(name, ns[i], kern);
            m += sprintf(m, "rows\tconv\t%ld\t%s\t%s\n", ns[i], kern, path_of(name));
        }
    m += sprintf(m, "missing\tconv\t25921\tcorrected\tSPH run failed: exit status 2\n");
    write_file("manifest.tsv", manifest);
    memset(&rep, 0, sizeof rep);
    return 0;
}

static int teardown(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < rep.ncases; k++)
        sph_case_free(rep.cases[k]);
    free(rep.e);
    free(rep.rows);
    return 0;
}

static const val_report_order *find_order(const char *kernel, const char *metric)
{
    size_t i;
    for (i = 0; i < rep.norders; i++)
        if (!strcmp(rep.orders[i].kernel, kernel) && !strcmp(rep.orders[i].metric, metric))
            return &rep.orders[i];
    fail_msg("no order for %s %s", kernel, metric);
    return NULL;
}

static void test_manifest_rows_and_missing(void **state)
{
    (void)state;
    sph_error_clear();
    if (val_report_manifest_read(path_of("manifest.tsv"), &rep))
        fail_msg("%s", sph_error_message());
    assert_int_equal(rep.ncases, 1);
    assert_int_equal(rep.nrows, 12);
    assert_int_equal(rep.nmissing, 1);
    assert_non_null(strstr(rep.missing[0], "25921 corrected: SPH run failed"));
}

/* e = C dx^p exactly: every pairwise order and the least-squares slope are p to rounding of text. */
static void test_orders_from_rows(void **state)
{
    const val_report_order *o;
    (void)state;
    assert_int_equal(val_report_orders(&rep), SPH_OK);
    o = find_order("corrected", "e_u");
    assert_int_equal(o->n, 3);
    assert_int_equal(o->particles[0], 441);
    assert_near(o->dx[2], 1.0 / 80, 1e-15);
    assert_near(o->pair[1], 2.0, TOL_TEXT);
    assert_near(o->pair[2], 2.0, TOL_TEXT);
    assert_true(o->have_fit);
    assert_near(o->fit.slope, 2.0, TOL_TEXT);
    /* residuals are the 1e-10 relative rounding of "%.9e", over log dx spreads of ~3 */
    assert_true(o->fit.stderr_slope < 1e-7);
    o = find_order("standard", "e_sigma");
    assert_near(o->fit.slope, 1.0, TOL_TEXT);
}

static void test_tables(void **state)
{
    (void)state;
    sph_error_clear();
    snprintf(rep.root, sizeof rep.root, "%s", dir); /* paths below the repository relative to it */
    if (val_report_tables_write(&rep, dir))
        fail_msg("%s", sph_error_message());
    rep.root[0] = '\0';
    assert_int_equal(count_prefix("summary.md", "- Gold reference of `conv`: `gold.csv`: "), 1);
    assert_int_equal(count_prefix("summary.csv", "conv,"), 12);
    assert_int_equal(count_prefix("summary.csv", "conv,441,corrected,e_u,"), 1);
    assert_int_equal(count_prefix("convergence.csv", "conv,corrected,e_u,pair,"), 2);
    assert_int_equal(count_prefix("convergence.csv", "conv,corrected,e_u,least-squares,"), 1);
    /* judged rows in the pass/fail table, info rows in the info table: each row once */
    assert_int_equal(count_prefix("summary.md", "| conv | 441 | standard | e_u |"), 1);
    assert_int_equal(count_prefix("summary.md", "| conv | 441 | corrected | e_sigma |"), 1);
    /* every case in the header; the headline: one table per case, a line per resolution x kernel with
       e_u and e_sigma (the rows' metrics), no balance or period column (no such rows) */
    assert_int_equal(count_prefix("summary.md", "Cases: conv. "), 1);
    assert_int_equal(count_prefix("summary.md", "### conv"), 1);
    assert_int_equal(count_prefix("summary.md", "| resolution | kernel | e_u (threshold) | verdict | e_sigma "
                                                "(threshold) | verdict |\n"), 1);
    assert_int_equal(count_prefix("summary.md", "| 441 | standard | 0.05 (0.004) | expected-fail | 1.5 (-) | "
                                                "info |"), 1);
    assert_int_equal(count_prefix("summary.md", "| 6561 | corrected | "), 1);
    assert_int_equal(count_substr("summary.md", "balance (threshold)"), 0);
    assert_int_equal(count_substr("summary.md", "period (threshold)"), 0);
    assert_int_equal(count_prefix("summary.md", "- conv 25921 corrected: SPH run failed"), 1);
    assert_int_equal(count_prefix("summary.tex", "\\toprule"), 1);
    assert_int_equal(count_prefix("summary.tex", "conv & 1681 & standard & e\\_u"), 1);
    assert_int_equal(count_prefix("metrics.json", "  \"complete\": false,"), 1);
    assert_int_equal(count_prefix("metrics.json", "  \"cases\": \"conv\","), 1);
    {
        void *mem;
        val_row *rows;
        size_t n, i, xfail = 0, pass = 0;
        assert_int_equal(val_csv_read_records(path_of("rows-441-standard.csv"), &val_rows_record, &mem, &n), SPH_OK);
        rows = mem;
        for (i = 0; i < n; i++) {
            xfail += rows[i].verdict == VAL_VERDICT_XFAIL;
            pass += rows[i].verdict == VAL_VERDICT_PASS;
        }
        assert_int_equal(xfail, 1);
        assert_int_equal(pass, 0);
        free(rows);
    }
}

/* The plots are checked through their data files and, for the time plots, the run CSVs plots.list names. */
static void test_plot_data(void **state)
{
    double x[32], y[32], fit[32];
    int n, i;
    (void)state;
    sph_error_clear();
    if (val_report_plots_write(&rep, dir))
        fail_msg("%s", sph_error_message());
    /* series: gnuplot reads the runs' CSVs, SPH 441 corrected (standard is expect_fail, left out) and the
       gold reference, in that order, on each of the three time plots */
    {
        char want[1400];
        snprintf(want, sizeof want, "nblocks=2; file1='%s'; title1='SPH 441 corrected'; file2='%s'; "
                                    "title2='gold reference'", path_of("sph-441-corrected.csv"), path_of("gold.csv"));
        assert_int_equal(count_substr("plots.list", want), 3);
        assert_int_equal(count_substr("plots.list", "sph-441-standard.csv"), 0);
        assert_int_equal(count_prefix("plots.list", "corner.gp\tconv-corner\tplottitle='conv'; nblocks=2; "), 1);
    }
    /* energy at 441: both kernels; balance = 2e-3 at t = 0.5 only, drift = 0.01 t */
    assert_int_equal(count_prefix("conv-energy-441.dat", "\""), 2);
    n = read_block("conv-energy-441.dat", 1, 4, y, 32);
    assert_int_equal(n, 11);
    /* K + U + D sums to E0 to rounding (1e-16) except at t = 0.5; "%.9e" keeps 2e-3 to 1e-12 */
    for (i = 0; i < n; i++)
        assert_near(y[i], i == 5 ? 2e-3 : 0.0, 1e-12);
    read_block("conv-energy-441.dat", 1, 5, y, 32);
    assert_near(y[10], 0.01, 1e-12);
    /* the D column and E + D + Whg: D = 0.01 t (less 2e-3 at t = 0.5), E + D = 1 elsewhere */
    read_block("conv-energy-441.dat", 1, 6, y, 32);
    assert_near(y[10], 0.01, 1e-12);
    assert_near(y[5], 0.005 - 2e-3, 1e-12);
    n = read_block("conv-energy-441.dat", 1, 7, y, 32);
    assert_int_equal(n, 11);
    for (i = 0; i < n; i++)
        assert_near(y[i], i == 5 ? 1.0 - 2e-3 : 1.0, 1e-12);
    /* convergence: e_u and e_sigma per kernel, the fitted line through the exact power law */
    assert_int_equal(count_prefix("conv-convergence.dat", "\""), 4);
    assert_int_equal(count_prefix("conv-convergence.dat", "\"corrected e_u, p = 2.00\""), 1);
    n = read_block("conv-convergence.dat", 0, 0, x, 32);
    read_block("conv-convergence.dat", 0, 1, y, 32);
    read_block("conv-convergence.dat", 0, 2, fit, 32);
    assert_int_equal(n, 3);
    for (i = 0; i < n; i++) {
        assert_near(y[i], 2.0 * x[i] * x[i], TOL_TEXT * y[i]);
        /* the line exp(c0 + p log dx) is rebuilt from text-rounded errors: 1e-7 relative is ample */
        assert_near(fit[i], y[i], 1e-7 * y[i]);
    }
    assert_int_equal(count_prefix("plots.list", "corner.gp\tconv-corner\t"), 1);
    assert_int_equal(count_prefix("plots.list", "energy.gp\tconv-energy-441\t"), 1);
    assert_int_equal(count_prefix("plots.list", "convergence.gp\tconv-convergence\t"), 1);
    assert_int_equal(count_prefix("plots.list", ""), 5);
    /* no window in the case: the time plots get window=0 (no line), summary.md no window note */
    assert_int_equal(count_prefix("plots.list", "displacement.gp\tconv-displacement\t"), 1);
    assert_int_equal(count_substr("plots.list", "; window=0\n"), 2);
    assert_int_equal(count_prefix("summary.md", "- **Window of"), 0);
}

/* A case with [thresholds] window: summary.md says so under the gold reference (with what the gold
   states, "(not stated)" for its missing keys) and the time plots draw the window. */
static void test_window_note(void **state)
{
    sph_case *c = rep.cases[0];
    (void)state;
    c->window = 0.5;
    sph_error_clear();
    if (val_report_tables_write(&rep, dir) || val_report_plots_write(&rep, dir))
        fail_msg("%s", sph_error_message());
    c->window = NAN;
    assert_int_equal(count_prefix("summary.md", "- **Window of `conv`: "), 1);
    assert_int_equal(count_substr("summary.md", "are over t <= 0.5**"), 1);
    assert_int_equal(count_substr("summary.md", "up to t = (not stated) (`est_window_tmax`)"), 1);
    assert_int_equal(count_substr("plots.list", "; window=0.5\n"), 2);
}

/* Two cases in one report: decay.dat holds each case's finest non-expect-fail SPH run, ux(t). */
static void test_decay_plot(void **state)
{
    val_report r2;
    char manifest[2048], *m = manifest;
    double y[32];
    size_t k;
    int n;
    (void)state;
    write_file("dec2.ini", "[case]\nname = dec2\n[geometry]\nW = 1\nH = 1\n[time]\nend = 1\noutput = 0.1\n" VAL_TEST_CASE_REST);
    write_energy_series("sph-441-dec2.csv", 2.0);
    write_rows_of("dec2", "rows-441-dec2.csv", 441, "corrected");
    m += sprintf(m, "suite\tconv\ncase\tconv\t%s\ngold\tconv\t%s\n", path_of("conv.ini"), path_of("gold.csv"));
    m += sprintf(m, "case\tdec2\t%s\ngold\tdec2\t%s\n", path_of("dec2.ini"), path_of("gold.csv"));
    m += sprintf(m, "sph\tconv\t441\tcorrected\t%s\n", path_of("sph-441-corrected.csv"));
    m += sprintf(m, "sph\tconv\t441\tstandard\t%s\n", path_of("sph-441-standard.csv"));
    m += sprintf(m, "sph\tdec2\t441\tcorrected\t%s\n", path_of("sph-441-dec2.csv"));
    m += sprintf(m, "rows\tconv\t441\tcorrected\t%s\n", path_of("rows-441-corrected.csv"));
    m += sprintf(m, "rows\tconv\t441\tstandard\t%s\n", path_of("rows-441-standard.csv"));
    m += sprintf(m, "rows\tdec2\t441\tcorrected\t%s\n", path_of("rows-441-dec2.csv"));
    write_file("manifest-decay.tsv", manifest);
    memset(&r2, 0, sizeof r2);
    sph_error_clear();
    if (val_report_manifest_read(path_of("manifest-decay.tsv"), &r2) || val_report_plots_write(&r2, dir))
        fail_msg("%s", sph_error_message());
    assert_int_equal(r2.ncases, 2);
    /* two blocks, the standard kernel (expect_fail) left out; ux = scale sin t written with %.9e */
    assert_int_equal(count_prefix("decay.dat", "\""), 2);
    assert_int_equal(count_prefix("decay.dat", "\"conv, SPH 441 corrected\" ux"), 1);
    assert_int_equal(count_prefix("decay.dat", "\"dec2, SPH 441 corrected\" ux"), 1);
    n = read_block("decay.dat", 0, 1, y, 32);
    assert_int_equal(n, 11);
    assert_near(y[10], 1.1 * sin(1.0), TOL_TEXT);
    n = read_block("decay.dat", 1, 1, y, 32);
    assert_near(y[10], 2.0 * sin(1.0), TOL_TEXT);
    assert_int_equal(count_prefix("plots.list", "decay.gp\tdecay\t"), 1);
    for (k = 0; k < r2.ncases; k++)
        sph_case_free(r2.cases[k]);
    free(r2.e);
    free(r2.rows);
}

static void headline_row(val_row *r, const char *case_name, long n, const char *kernel, const char *metric,
                         double value, val_verdict v)
{
    val_rows_init(r);
    strcpy(r->case_name, case_name);
    r->particles = n;
    strcpy(r->kernel, kernel);
    strcpy(r->metric, metric);
    r->value = value;
    r->verdict = v;
}

/* The headline of a case: lines by resolution (kernels in the order of the rows), a column per headline
   metric that has a row (period here, no balance), the judged row of a metric with two (a second
   reference), other cases and other metrics left out. */
static void test_headline(void **state)
{
    static val_row rows[8];
    static val_report r;
    val_report_head_line lines[8];
    int have[VAL_REPORT_NHEAD];
    size_t n;
    (void)state;
    headline_row(&rows[0], "osc", 1681, "corrected", "e_u", 0.01, VAL_VERDICT_PASS);
    headline_row(&rows[1], "osc", 441, "corrected", "period", 0.27, VAL_VERDICT_INFO);
    headline_row(&rows[2], "osc", 441, "corrected", "period", 0.28, VAL_VERDICT_FAIL);
    headline_row(&rows[3], "osc", 441, "othercode", "e_u", 0.5, VAL_VERDICT_FAIL);
    headline_row(&rows[4], "osc", 441, "corrected", "e_u", 0.04, VAL_VERDICT_PASS);
    headline_row(&rows[5], "osc", 441, "corrected", "drift", 0.1, VAL_VERDICT_INFO);
    headline_row(&rows[6], "other", 441, "corrected", "balance", 0.1, VAL_VERDICT_PASS);
    r.rows = rows;
    r.nrows = 7;
    n = val_report_headline(&r, "osc", lines, 8, have);
    assert_int_equal(n, 3);
    assert_int_equal(have[VAL_REPORT_HEAD_E_U], 1);
    assert_int_equal(have[VAL_REPORT_HEAD_E_SIGMA], 0);
    assert_int_equal(have[VAL_REPORT_HEAD_EU_L2], 0);
    assert_int_equal(have[VAL_REPORT_HEAD_BALANCE], 0); /* only in the other case */
    assert_int_equal(have[VAL_REPORT_HEAD_PERIOD], 1);
    assert_int_equal(lines[0].particles, 441);
    assert_string_equal(lines[0].kernel, "corrected");
    assert_ptr_equal(lines[0].r[VAL_REPORT_HEAD_E_U], &rows[4]);
    assert_ptr_equal(lines[0].r[VAL_REPORT_HEAD_PERIOD], &rows[2]);
    assert_string_equal(lines[1].kernel, "othercode");
    assert_null(lines[1].r[VAL_REPORT_HEAD_PERIOD]);
    assert_int_equal(lines[2].particles, 1681);
    assert_ptr_equal(lines[2].r[VAL_REPORT_HEAD_E_U], &rows[0]);
    /* more lines than room: the first ones kept */
    assert_int_equal(val_report_headline(&r, "osc", lines, 1, have), 1);
    /* an exact case: the field errors against u* replace the probe errors */
    headline_row(&rows[7], "osc", 441, "corrected", "eu_l2", 0.1, VAL_VERDICT_PASS);
    r.nrows = 8;
    val_report_headline(&r, "osc", lines, 8, have);
    assert_int_equal(have[VAL_REPORT_HEAD_EU_L2], 1);
    assert_int_equal(have[VAL_REPORT_HEAD_E_U], 0);
    assert_int_equal(have[VAL_REPORT_HEAD_PERIOD], 1);
}

/* Field files on the 3 x 3 grid of the unit square at t = 0, 0.5, 1: the gold u = (1 + t, 0),
   sigma_xx = 1; the SPH run ux + 0.2 at the centre at t = 0.5 and sxy + 0.1 everywhere; the FEM run
   uy + 0.05 everywhere. */
static void write_field_file(const char *name, int which)
{
    FILE *f = fopen(path_of(name), "w");
    int k, p;
    assert_non_null(f);
    fputs("# fields_grid: 3 x 3\nt,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz\n", f);
    for (k = 0; k < 3; k++)
        for (p = 0; p < 9; p++) {
            const double t = 0.5 * k, X = 0.5 * (p % 3), Y = 0.5 * (p / 3);
            const double dux = which == 1 && k == 1 && p == 4 ? 0.2 : 0.0;
            fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,0,0,1,0,%.17g,0\n", t, X, Y, 1.0 + t + dux,
                    which == 2 ? 0.05 : 0.0, which == 1 ? 0.1 : 0.0);
        }
    fclose(f);
}

/* the columns of the line of point (X, Y) of a map's data file */
static void map_point(const char *name, double X, double Y, double v[4])
{
    FILE *f = fopen(path_of(name), "r");
    char line[1024];
    int found = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        char *p = line;
        double x, y;
        if (line[0] == '#' || line[0] == '\n')
            continue;
        x = strtod(p, &p);
        y = strtod(p, &p);
        if (x == X && y == Y) {
            int k;
            for (k = 0; k < 4; k++)
                v[k] = strtod(p, &p);
            found++;
        }
    }
    fclose(f);
    assert_int_equal(found, 1);
}

/* A case with [fields] and a gold field file: the field errors over time and a map at each [fields] maps
   time, SPH beside the matched FEM run (the rows' matched reference names it). */
static void test_field_maps(void **state)
{
    static val_report fr;
    char manifest[4096], *m = manifest;
    val_row r;
    double v[4], y[8];
    FILE *f;
    size_t k;
    (void)state;
    write_file("fld.ini", "[case]\nname = fld\n[geometry]\nW = 1\nH = 1\n[time]\nend = 1\noutput = 0.5\n"
                          "[fields]\nnx = 3\nny = 3\nmaps = 0.5, 1\n" VAL_TEST_CASE_REST);
    write_energy_series("fld-gold.csv", 1.0);
    write_energy_series("fld-sph.csv", 1.1);
    write_energy_series("fld-fem.csv", 1.0);
    write_field_file("fld-gold.fields.csv", 0);
    write_field_file("fld-sph.fields.csv", 1);
    write_field_file("fld-fem.fields.csv", 2);
    val_rows_init(&r);
    strcpy(r.case_name, "fld");
    r.particles = 441;
    strcpy(r.kernel, "corrected");
    strcpy(r.metric, "e_u");
    r.value = 0.1;
    strcpy(r.matched.ref, "fem m=10 euler 400");
    f = fopen(path_of("fld-rows.csv"), "w");
    assert_non_null(f);
    assert_int_equal(val_csv_write_records(f, &val_rows_record, &r, 1), SPH_OK);
    fclose(f);
    m += sprintf(m, "suite\tfld\ncase\tfld\t%s\ngold\tfld\t%s\n", path_of("fld.ini"), path_of("fld-gold.csv"));
    m += sprintf(m, "fem\tfld\tm=10 euler 400\t%s\n", path_of("fld-fem.csv"));
    m += sprintf(m, "sph\tfld\t441\tcorrected\t%s\n", path_of("fld-sph.csv"));
    m += sprintf(m, "rows\tfld\t441\tcorrected\t%s\n", path_of("fld-rows.csv"));
    write_file("fld-manifest.tsv", manifest);
    sph_error_clear();
    if (val_report_manifest_read(path_of("fld-manifest.tsv"), &fr) || val_report_tables_write(&fr, dir) ||
        val_report_plots_write(&fr, dir))
        fail_msg("%s", sph_error_message());
    assert_int_equal(count_prefix("plots.list", "fields.gp\tfld-fields\tdatafile='fld-fields.dat'; "
                                                "plottitle='fld'; nblocks=2\n"), 1);
    assert_int_equal(count_prefix("plots.list", "fieldmap.gp\tfld-map-441-corrected-t0.5\t"), 1);
    assert_int_equal(count_prefix("plots.list", "fieldmap.gp\tfld-map-441-corrected-t1\t"), 1);
    assert_int_equal(count_substr("plots.list", "; hasfem=1; umax=2.000000000e-01; smax=1.414213562e-01"), 1);
    assert_int_equal(count_substr("summary.md", "`<case>-map-<resolution>-<kernel>-t<time>`"), 1);
    /* the map at t = 0.5: |e_u| 0.2 at the centre (SPH), 0.05 everywhere (FEM); |e_sigma| sqrt(2) 0.1 (sxy
       counts twice) and 0 */
    map_point("fld-map-441-corrected-t0.5.dat", 0.5, 0.5, v);
    assert_near(v[0], 0.2, TOL_TEXT);
    assert_near(v[1], sqrt(2.0) * 0.1, TOL_TEXT);
    assert_near(v[2], 0.05, TOL_TEXT);
    assert_near(v[3], 0.0, 0.0);
    map_point("fld-map-441-corrected-t0.5.dat", 1.0, 0.0, v);
    assert_near(v[0], 0.0, 0.0);
    map_point("fld-map-441-corrected-t1.dat", 0.5, 0.5, v);
    assert_near(v[0], 0.0, 0.0);
    /* over time: SPH e_L2(u) = 0.2 sqrt(1/4) at t = 0.5 over max_t |u_gold|_L2 = 2; FEM 0.05 / 2 */
    assert_int_equal(read_block("fld-fields.dat", 0, 1, y, 8), 3);
    assert_near(y[1], 0.05, TOL_TEXT);
    assert_near(y[0], 0.0, 0.0);
    assert_int_equal(read_block("fld-fields.dat", 1, 1, y, 8), 3);
    assert_near(y[2], 0.025, TOL_TEXT);
    for (k = 0; k < fr.ncases; k++)
        sph_case_free(fr.cases[k]);
    free(fr.e);
    free(fr.rows);
}

/* gnuplot's strings are in single quotes: a quote of a path or a title is doubled in plots.list, and a line
   whose strings would not fit says so instead of a cut string */
static void test_plot_line_quotes(void **state)
{
    char big[9000];
    FILE *f = fopen(path_of("quotes.list"), "w");
    (void)state;
    assert_non_null(f);
    val_report_plot_line(f, "energy.gp", "stem", "it's/a'b.dat", "O'Brien's code", 1, "; file1='x'");
    memset(big, '\'', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    val_report_plot_line(f, "energy.gp", "stem2", NULL, big, 1, "");
    fclose(f);
    assert_int_equal(count_prefix("quotes.list", "energy.gp\tstem\tdatafile='it''s/a''b.dat'; "
                                                 "plottitle='O''Brien''s code'; nblocks=1; file1='x'\n"), 1);
    assert_int_equal(count_prefix("quotes.list", "energy.gp\tstem2\tplottitle='(title too long)'; nblocks=1\n"), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_manifest_rows_and_missing),
        cmocka_unit_test(test_orders_from_rows),
        cmocka_unit_test(test_tables),
        cmocka_unit_test(test_plot_data),
        cmocka_unit_test(test_window_note),
        cmocka_unit_test(test_decay_plot),
        cmocka_unit_test(test_headline),
        cmocka_unit_test(test_field_maps),
        cmocka_unit_test(test_plot_line_quotes),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("sph_report", tests, setup, teardown);
}
