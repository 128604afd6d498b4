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

#include "val_report.h"
#include "val_variant.h"

#define TEST_FILES_DIR VAL_TEST_TMPDIR
#include "test_files.h"

/* Inputs are written with "%.17g" (exact) and each metric is a few flops on O(1) values. */
#define TOL_ROUND 1e-12
/* Values that pass through the "%.9e" text of the variant rows and data files. */
#define TOL_TEXT 1e-8







/* t = 0, 0.1, ..., 1. Gold: ux = t, sxx = 2. A run: ux = 1.1 t, sxx = 2.5, so e_u = 0.1 and
   e_sigma = 0.25; K + U = 1 - 0.01 t (drift 0.01); Whg = 0.01 t except 2e-3 short at t = 0.5
   (balance 2e-3); hg = 0.1 t (max 0.1). */
static void write_series(const char *name, const char *meta, int is_run)
{
    FILE *f = fopen(path_of(name), "w");
    int i;
    assert_non_null(f);
    fputs(meta, f);
    fputs("t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,hg\n", f);
    for (i = 0; i <= 10; i++) {
        double t = 0.1 * i, e = is_run ? 1.0 - 0.01 * t : 1.0;
        double w = is_run ? 0.01 * t - (i == 5 ? 2e-3 : 0.0) : 0.0;
        fprintf(f, "%.17g,%.17g,0,%.17g,0,0,0,%.17g,%.17g,0,%.17g,%.17g,%.17g\n", t, (is_run ? 1.1 : 1.0) * t,
                is_run ? 2.5 : 2.0, 0.5 * e, 0.5 * e, w, e, is_run ? 0.1 * t : 0.0);
    }
    fclose(f);
}

static const char *run_meta(const char *kernel, const char *deformation, const char *force, char *buf, size_t cap)
{
    snprintf(buf, cap, "# case: var\n# particles: 441\n# kernel: %s\n# deformation: %s\n# force: %s\n"
                       "# wall_time_s: 3.5\n# steps: 1200\n# neighbour_rebuilds: 7\n", kernel, deformation, force);
    return buf;
}

static const char *const breakdown_marker =
    "reason: step 2263, t = 3.42681: J = -0.492454 <= 0 at particle 418, reference position (0.95, 0.95)\n"
    "exit_status: 2\nwall_time_s: 0.4\n";

static sph_case *the_case;

static int setup(void **state)
{
    char meta[512];
    (void)state;
    write_file("var.ini", "[case]\nname = var\n[geometry]\nW = 1\nH = 1\n[time]\nend = 1\noutput = 0.1\n" VAL_TEST_CASE_REST);
    write_series("gold.csv", "# case: var\n# est_err_u: 1e-4\n", 0);
    write_series("run-ok.csv", run_meta("corrected", "rate", "adjoint", meta, sizeof meta), 1);
    remove(path_of("run-broken.csv"));
    write_file("run-broken.csv.broken", breakdown_marker);
    remove(path_of("run-none.csv"));
    remove(path_of("run-none.csv.broken"));
    sph_error_clear();
    if (sph_case_read(path_of("var.ini"), &the_case))
        fail_msg("%s", sph_error_message());
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    sph_case_free(the_case);
    return 0;
}

static val_variant_key key_of(const char *k, const char *d, const char *f)
{
    val_variant_key key;
    key.particles = 441;
    key.kernel = k;
    key.deformation = d;
    key.force = f;
    return key;
}

/* A completed variant: the known e_u, e_sigma, drift, balance, hg and the run's metadata. */
static void test_measure_known(void **state)
{
    val_variant_key key = key_of("corrected", "rate", "adjoint");
    val_variant v;
    (void)state;
    sph_error_clear();
    if (val_variant_from_files(the_case, &key, path_of("run-ok.csv"), path_of("gold.csv"), &v))
        fail_msg("%s", sph_error_message());
    assert_int_equal(v.status, VAL_VARIANT_OK);
    assert_string_equal(v.case_name, "var");
    assert_string_equal(v.deformation, "rate");
    assert_near(v.e_u, 0.1, TOL_ROUND);
    assert_near(v.e_sigma, 0.25, TOL_ROUND);
    assert_near(v.drift, 0.01, TOL_ROUND);
    assert_near(v.balance, 2e-3, TOL_ROUND);
    assert_near(v.hg, 0.1, TOL_ROUND);
    /* metadata numbers are parsed from their text: exact */
    assert_near(v.wall_s, 3.5, 0.0);
    assert_near(v.steps, 1200.0, 0.0);
    assert_near(v.rebuilds, 7.0, 0.0);
    assert_true(isnan(v.t_break));
}

/* With [thresholds] window = 0.5 the variant's e_u and e_sigma are over t <= 0.5, as the pass/fail
   rows: a run equal to the gold there (ux = t, sxx = 2) that departs after it (ux += t - 0.5,
   sxx += t - 0.5) has e_u = e_sigma = 0; a gold without the window keys is an input error. */
static void test_measure_window(void **state)
{
    val_variant_key key = key_of("corrected", "rate", "adjoint");
    val_variant v;
    sph_case *c;
    char meta[512];
    FILE *f;
    int i;
    (void)state;
    write_file("var-win.ini", "[case]\nname = var\n[geometry]\nW = 1\nH = 1\n[time]\nend = 1\noutput = 0.1\n"
                              "[thresholds]\nwindow = 0.5\n" VAL_TEST_CASE_REST);
    write_file("gold-win.csv", "# case: var\n# est_window_tmax: 0.5\n# est_err_u_window: 1e-4\n"
                               "# est_err_sigma_window: 1e-4\n# est_err_u: 1e-3\n# est_err_sigma: 1e-3\n");
    f = fopen(path_of("gold-win.csv"), "a");
    assert_non_null(f);
    fputs("t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,hg\n", f);
    for (i = 0; i <= 10; i++)
        fprintf(f, "%.17g,%.17g,0,2,0,0,0,0.5,0.5,0,0,1,0\n", 0.1 * i, 0.1 * i);
    fclose(f);
    f = fopen(path_of("run-win.csv"), "w");
    assert_non_null(f);
    fputs(run_meta("corrected", "rate", "adjoint", meta, sizeof meta), f);
    fputs("t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,hg\n", f);
    for (i = 0; i <= 10; i++) {
        double t = 0.1 * i, d = i > 5 ? t - 0.5 : 0.0;
        fprintf(f, "%.17g,%.17g,0,%.17g,0,0,0,0.5,0.5,0,0,1,0\n", t, t + d, 2.0 + d);
    }
    fclose(f);
    sph_error_clear();
    if (sph_case_read(path_of("var-win.ini"), &c))
        fail_msg("%s", sph_error_message());
    if (val_variant_from_files(c, &key, path_of("run-win.csv"), path_of("gold-win.csv"), &v))
        fail_msg("%s", sph_error_message());
    assert_near(v.e_u, 0.0, TOL_ROUND);
    assert_near(v.e_sigma, 0.0, TOL_ROUND);
    sph_error_clear();
    assert_int_equal(val_variant_from_files(c, &key, path_of("run-win.csv"), path_of("gold.csv"), &v),
                     SPH_EINVAL);
    assert_non_null(strstr(sph_error_message(), "est_window_tmax"));
    sph_case_free(c);
}

/* A broken-down variant: no CSV, the marker of sph-run: a result with its time, step and reason. */
static void test_breakdown_from_marker(void **state)
{
    val_variant_key key = key_of("corrected", "referential", "collocation");
    val_variant v;
    (void)state;
    sph_error_clear();
    if (val_variant_from_files(the_case, &key, path_of("run-broken.csv"), path_of("gold.csv"), &v))
        fail_msg("%s", sph_error_message());
    assert_int_equal(v.status, VAL_VARIANT_BROKE);
    assert_string_equal(v.force, "collocation");
    /* strtod of the solver's own "%g" text: exact */
    assert_near(v.t_break, 3.42681, 0.0);
    assert_int_equal(v.step_break, 2263);
    assert_string_equal(v.reason, "J = -0.492454 <= 0 at particle 418, reference position (0.95, 0.95)");
    assert_near(v.wall_s, 0.4, 0.0);
    assert_true(isnan(v.e_u) && isnan(v.e_sigma) && isnan(v.drift) && isnan(v.balance) && isnan(v.hg));
}

/* The other messages of the solver: step and time inside the text, or neither. */
static void test_breakdown_messages(void **state)
{
    val_variant_key key = key_of("standard", "rate", "collocation");
    val_variant v;
    (void)state;
    sph_error_clear();
    val_variant_init(&v, the_case, &key);
    assert_int_equal(val_variant_breakdown("reason: NaN/Inf in the solution at particle 5 (0.1, 0.2), step 12, "
                                           "t = 0.3\n", &v), SPH_OK);
    assert_int_equal(v.step_break, 12);
    assert_near(v.t_break, 0.3, 0.0);
    assert_non_null(strstr(v.reason, "NaN/Inf in the solution at particle 5"));
    val_variant_init(&v, the_case, &key);
    assert_int_equal(val_variant_breakdown("reason: singular kernel correction in the current configuration\n"
                                           "wall_time_s: 1.5\n", &v), SPH_OK);
    assert_int_equal(v.status, VAL_VARIANT_BROKE);
    assert_true(isnan(v.t_break));
    assert_int_equal(v.step_break, 0);
    assert_string_equal(v.reason, "singular kernel correction in the current configuration");
    assert_near(v.wall_s, 1.5, 0.0);
    val_variant_init(&v, the_case, &key);
    assert_int_equal(val_variant_breakdown("exit_status: 2\n", &v), SPH_EFORMAT);
}

/* Neither a CSV nor a marker is an input error (the report lists it as missing), and so is a run whose
   metadata names another variant. */
static void test_input_errors(void **state)
{
    val_variant_key key = key_of("corrected", "rate", "adjoint");
    val_variant_key wrong = key_of("corrected", "referential", "adjoint");
    val_variant v;
    (void)state;
    sph_error_clear();
    assert_int_equal(val_variant_from_files(the_case, &key, path_of("run-none.csv"), path_of("gold.csv"), &v),
                     SPH_EIO);
    assert_non_null(strstr(sph_error_message(), "run-none.csv: the run wrote neither its CSV nor a breakdown marker"));
    assert_int_equal(val_variant_from_files(the_case, &wrong, path_of("run-ok.csv"), path_of("gold.csv"), &v),
                     SPH_EFORMAT);
    assert_non_null(strstr(sph_error_message(), "metadata says deformation rate, the variant expects referential"));
}

/* Rows survive the CSV: numbers to the "%.9e" text, the reason with its commas as ';'. */
static void test_rows_roundtrip(void **state)
{
    val_variant_key k1 = key_of("corrected", "rate", "adjoint"), k2 = key_of("corrected", "referential", "collocation");
    val_variant v[2], *back;
    void *mem;
    size_t n;
    FILE *f;
    (void)state;
    sph_error_clear();
    assert_int_equal(val_variant_from_files(the_case, &k1, path_of("run-ok.csv"), path_of("gold.csv"), &v[0]),
                     SPH_OK);
    assert_int_equal(
        val_variant_from_files(the_case, &k2, path_of("run-broken.csv"), path_of("gold.csv"), &v[1]), SPH_OK);
    f = fopen(path_of("rows.csv"), "w");
    assert_non_null(f);
    assert_int_equal(val_csv_write_records(f, &val_variant_record, v, 2), SPH_OK);
    fclose(f);
    if (val_csv_read_records(path_of("rows.csv"), &val_variant_record, &mem, &n))
        fail_msg("%s", sph_error_message());
    back = mem;
    assert_int_equal(n, 2);
    assert_int_equal(back[0].status, VAL_VARIANT_OK);
    assert_int_equal(back[0].particles, 441);
    assert_near(back[0].e_sigma, 0.25, TOL_TEXT);
    assert_near(back[0].balance, 2e-3, TOL_TEXT * 2e-3);
    assert_int_equal(back[1].status, VAL_VARIANT_BROKE);
    assert_near(back[1].t_break, 3.42681, TOL_TEXT);
    assert_int_equal(back[1].step_break, 2263);
    assert_true(isnan(back[1].e_u));
    assert_string_equal(back[1].reason, "J = -0.492454 <= 0 at particle 418; reference position (0.95; 0.95)");
    free(back);
}

/* End to end on synthetic inputs: rows from val_variant's library, a manifest as sph-report writes it,
   then the tables and the plot data of the report. */
static void write_variant_row(const char *run, const char *k, const char *d, const char *fo, const char *rows)
{
    val_variant_key key = key_of(k, d, fo);
    val_variant v;
    FILE *f;
    sph_error_clear();
    if (val_variant_from_files(the_case, &key, path_of(run), path_of("gold.csv"), &v))
        fail_msg("%s", sph_error_message());
    f = fopen(path_of(rows), "w");
    assert_non_null(f);
    assert_int_equal(val_csv_write_records(f, &val_variant_record, &v, 1), SPH_OK);
    fclose(f);
}

static void test_report_variants(void **state)
{
    static const char *const v[5][4] = {
        {"corrected", "referential", "adjoint", "ok"},     {"corrected", "rate", "adjoint", "ok"},
        {"corrected", "referential", "collocation", "broken"}, {"standard", "referential", "adjoint", "ok"},
        {"corrected-fd", "rate", "collocation", "ok"}};
    static val_report rep;
    char manifest[8192], *m = manifest, meta[512];
    double y[32];
    size_t i;
    int n;
    (void)state;
    m += sprintf(m, "suite\tvar\ncase\tvar\t%s\ngold\tvar\t%s\n", path_of("var.ini"), path_of("gold.csv"));
    for (i = 0; i < 5; i++) {
        char run[128], rows[128];
        snprintf(run, sizeof run, "r-%s-%s-%s.csv", v[i][0], v[i][1], v[i][2]);
        snprintf(rows, sizeof rows, "r-%s-%s-%s.row.csv", v[i][0], v[i][1], v[i][2]);
        remove(path_of(run));
        if (strcmp(v[i][3], "ok") == 0)
            write_series(run, run_meta(v[i][0], v[i][1], v[i][2], meta, sizeof meta), 1);
        else {
            char marker[160];
            snprintf(marker, sizeof marker, "%s.broken", run);
            write_file(marker, breakdown_marker);
        }
        write_variant_row(run, v[i][0], v[i][1], v[i][2], rows);
        m += sprintf(m, "vsph\tvar\t441\t%s/%s/%s\t%s\n", v[i][0], v[i][1], v[i][2], path_of(run));
        m += sprintf(m, "variant\tvar\t441\t%s/%s/%s\t%s\n", v[i][0], v[i][1], v[i][2], path_of(rows));
    }
    /* a variant row that cannot be read is a missing comparison, not a row */
    m += sprintf(m, "variant\tvar\t1681\tcorrected/rate/adjoint\t%s\n", path_of("no-such.row.csv"));
    write_file("manifest.tsv", manifest);

    memset(&rep, 0, sizeof rep);
    sph_error_clear();
    if (val_report_manifest_read(path_of("manifest.tsv"), &rep))
        fail_msg("%s", sph_error_message());
    assert_int_equal(rep.nvariants, 5);
    assert_int_equal(rep.nrows, 0);
    assert_int_equal(rep.nmissing, 1);
    assert_non_null(strstr(rep.missing[0], "var 1681 corrected/rate/adjoint: no variant row"));
    if (val_report_orders(&rep) || val_report_tables_write(&rep, VAL_TEST_TMPDIR) ||
        val_report_plots_write(&rep, VAL_TEST_TMPDIR))
        fail_msg("%s", sph_error_message());

    /* summary.md: the section, one row per variant, values at "%.3g", the breakdown rendered as such */
    assert_int_equal(count_prefix("summary.md", "## Variants"), 1);
    assert_int_equal(count_prefix("summary.md", "Variants study: 5 variants, 1 broke down"), 1);
    assert_int_equal(count_prefix("summary.md", "| var | 441 | "), 5);
    assert_int_equal(count_prefix("summary.md", "| var | 441 | corrected | rate | adjoint | 0.1 | 0.25 | 0.01 | 0.002 "
                                                "| 0.1 | 3.5 | 1200 | 7 | completed |"), 1);
    assert_int_equal(count_prefix("summary.md", "| var | 441 | corrected | referential | collocation | - | - | - | - "
                                                "| - | 0.4 | - | - | broke down at t = 3.43 (step 2263): J = "
                                                "-0.492454 <= 0 at particle 418; reference position (0.95; 0.95) |"),
                     1);
    /* variants.csv: the rows; variants.tex: the booktabs table; metrics.json: the same rows */
    assert_int_equal(count_prefix("variants.csv", "var,441,"), 5);
    assert_int_equal(count_prefix("variants.csv", "var,441,corrected,referential,collocation,broke-down,,,,,,"), 1);
    assert_int_equal(count_prefix("variants.tex", "\\toprule"), 1);
    assert_int_equal(count_prefix("variants.tex", "var & 441 & corrected & rate & adjoint & 0.1 & 0.25 & 0.01 & "
                                                  "0.002 & 0.1 & 3.5 & completed \\\\"), 1);
    assert_int_equal(count_substr("variants.tex", "collocation & -- & -- & -- & -- & -- & 0.4 & broke down at $t = 3.43$"),
                     1);
    assert_int_equal(count_prefix("metrics.json", "  \"variants\": ["), 1);
    assert_int_equal(count_substr("metrics.json", "\"status\": \"broke-down\""), 1);
    /* the broken-down variant's breakdown object: t, step, reason */
    {
        json_t *root = json_load_file(path_of("metrics.json"), 0, NULL), *v, *b = NULL;
        size_t i, nb = 0;
        assert_non_null(root);
        json_array_foreach(json_object_get(root, "variants"), i, v)
            if (json_is_object(json_object_get(v, "breakdown"))) {
                b = json_object_get(v, "breakdown");
                nb++;
            }
        assert_int_equal(nb, 1);
        assert_near(json_real_value(json_object_get(b, "t")), 3.42681, 0.0);
        assert_int_equal(json_integer_value(json_object_get(b, "step")), 2263);
        assert_true(json_is_string(json_object_get(b, "reason")));
        assert_int_equal(json_object_size(b), 3);
        json_decref(root);
    }
    assert_int_equal(count_substr("metrics.json", "\"status\": \"completed\""), 4);

    /* plot data: the three completed main variants, the broken one noted, corrected-fd not a main one */
    assert_int_equal(count_prefix("var-variants-energy-441.dat", "\""), 3);
    assert_int_equal(count_prefix("var-variants-energy-441.dat", "\"corrected referential adjoint\""), 1);
    assert_int_equal(count_prefix("var-variants-energy-441.dat", "\"standard referential adjoint\""), 1);
    assert_int_equal(count_prefix("var-variants-energy-441.dat",
                                  "# corrected referential collocation: broke down at t = 3.43: J = "), 1);
    /* E/E0 - 1 = -0.01 t; (E + D + Whg)/E0 - 1 = -2e-3 at t = 0.5, else 0: sums of O(1) values rounded
       to 1e-16, written with "%.9e" (1e-9 relative of 1e-2) */
    n = read_block("var-variants-energy-441.dat", 1, 1, y, 32);
    assert_int_equal(n, 11);
    assert_near(y[10], -0.01, 1e-12);
    read_block("var-variants-energy-441.dat", 1, 2, y, 32);
    for (i = 0; i < 11; i++)
        assert_near(y[i], i == 5 ? -2e-3 : 0.0, 1e-12);
    assert_int_equal(count_prefix("plots.list", "variants-energy.gp\tvar-variants-energy-441\t"), 1);
    /* no pass/fail rows in this report: no series or energy plots of (stale) pass/fail runs */
    assert_int_equal(count_prefix("plots.list", ""), 1);
    assert_null(fopen(path_of("var-convergence.dat"), "r"));
    assert_int_equal(count_prefix("summary.md", "No pass/fail comparison ran in this invocation."), 1);
    assert_int_equal(count_substr("plots.list", "nblocks=3; notes='corrected referential collocation broke down at "
                                                "t = 3.43'"), 1);
    assert_int_equal(count_substr("summary.md", "`<case>-variants-energy-<resolution>`"), 1);
    for (i = 0; i < rep.ncases; i++)
        sph_case_free(rep.cases[i]);
    free(rep.e);
    free(rep.rows);
    free(rep.variants);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_measure_known),        cmocka_unit_test(test_measure_window),
        cmocka_unit_test(test_breakdown_from_marker), cmocka_unit_test(test_breakdown_messages),
        cmocka_unit_test(test_input_errors),         cmocka_unit_test(test_rows_roundtrip),
        cmocka_unit_test(test_report_variants),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("sph_variants", tests, setup, teardown);
}
