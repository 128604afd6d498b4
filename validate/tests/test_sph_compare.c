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

#include "sph_case.h"
#include "test_case_text.h"
#include "val_cli.h"
#include "val_compare.h"
#include "val_metrics.h"
#include "val_order.h"
#include "val_rows.h"
#include "val_series.h"
#include "val_timegrid.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Rounding: values go through "%.17g" text exactly, and each metric is a few dozen flops. */
#define TOL_ROUND 1e-12

/* cmocka's assert_float_equal compares in single precision: too coarse for these tolerances. */
#define assert_near(a, b, tol) assert_near_impl((a), (b), (tol), #a, __FILE__, __LINE__)
static void assert_near_impl(double a, double b, double tol, const char *expr, const char *file, int line)
{
    if (!(fabs(a - b) <= tol))
        fail_msg("%s:%d: %s = %.17g, expected %.17g +- %g", file, line, expr, a, b, tol);
}

typedef void (*probe_fn)(double t, double *v);

static char *tmp_path(const char *name)
{
    static char buf[8][1024];
    static int k;
    char *p = buf[k++ % 8];
    snprintf(p, 1024, "%s/%s", VAL_TEST_TMPDIR, name);
    return p;
}

static const char *const cols12 = "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E";

/* Writes rows t = t0 + i dt, i = 0..n-1, skipping time index `skip` (-1: none); v[0..10] from fn. */
static const char *write_series(const char *name, const char *meta, double t0, double dt, int n, int skip,
                                probe_fn fn)
{
    const char *path = tmp_path(name);
    FILE *f = fopen(path, "w");
    int i, k;
    assert_non_null(f);
    if (meta)
        fputs(meta, f);
    fprintf(f, "%s,hg\n", cols12);
    for (i = 0; i < n; i++) {
        double t = t0 + i * dt, v[12];
        if (i == skip)
            continue;
        fn(t, v);
        fprintf(f, "%.17g", t);
        for (k = 0; k < 12; k++)
            fprintf(f, ",%.17g", v[k]);
        fputc('\n', f);
    }
    fclose(f);
    return path;
}

static const char *write_text(const char *name, const char *text)
{
    const char *path = tmp_path(name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static void energy_fill(double t, double *v)
{
    v[6] = 0.6 + 0.2 * cos(t);
    v[7] = 0.4 - 0.2 * cos(t);
    v[8] = 0.0;
    v[9] = 0.0;
    v[10] = v[6] + v[7];
    v[11] = 0.0;
}

#define OMEGA (M_PI / 2.0)
#define PHI (M_PI / 5.0)

static void sine_ref(double t, double *v)
{
    memset(v, 0, 12 * sizeof *v);
    v[0] = sin(OMEGA * t);
    v[2] = 2.0 * sin(OMEGA * t);
    energy_fill(t, v);
}

static void sine_shifted(double t, double *v)
{
    memset(v, 0, 12 * sizeof *v);
    v[0] = sin(OMEGA * t + PHI);
    v[2] = 2.0 * sin(OMEGA * t + PHI);
    energy_fill(t, v);
}

static void smooth_ref(double t, double *v)
{
    double w = 2.0 * M_PI / 5.0;
    v[0] = sin(w * t);
    v[1] = 0.5 * sin(2.0 * w * t);
    v[2] = 3.0 * sin(w * t);
    v[3] = -sin(w * t);
    v[4] = 0.7 * sin(3.0 * w * t);
    v[5] = 0.2 * sin(w * t);
    energy_fill(t, v);
}

static void smooth_scaled(double t, double *v)
{
    int k;
    smooth_ref(t, v);
    for (k = 0; k < 6; k++)
        v[k] *= 1.1;
}

static val_series *read_ok(const char *path)
{
    val_series *s = NULL;
    sph_error_clear();
    if (val_series_read(path, &s) != SPH_OK)
        fail_msg("%s", sph_error_message());
    return s;
}

static void assert_contains(const char *hay, const char *needle)
{
    if (!strstr(hay, needle))
        fail_msg("message \"%s\" does not contain \"%s\"", hay, needle);
}

/* u = sin(w t + phi) against sin(w t): max |diff| = 2 sin(phi/2), attained on the grid. */
static void test_shifted_sine_known_max_error(void **state)
{
    val_series *ref, *run;
    val_accuracy acc;
    double n = 160.0, e_rms;
    (void)state;
    ref = read_ok(write_series("sine_ref.csv", NULL, 0.0, 0.05, 161, -1, sine_ref));
    run = read_ok(write_series("sine_run.csv", NULL, 0.0, 0.05, 161, -1, sine_shifted));
    assert_int_equal(val_metrics_compare(run, ref, 0.05, 8.0, INFINITY, &acc), SPH_OK);
    /* the maxima of |sin(wt)| (t = 1) and of |cos(wt + phi/2)| (t = 1.8) are grid points: rounding only */
    assert_near(acc.e_u, 2.0 * sin(PHI / 2.0), TOL_ROUND);
    assert_near(acc.e_sigma, 2.0 * sin(PHI / 2.0), TOL_ROUND);
    assert_near(acc.e_comp[VAL_SXX], 2.0 * sin(PHI / 2.0), TOL_ROUND);
    /* rows 0..159 span two periods exactly (sums of sin^2 are N/2); row 160 adds sin^2(phi) */
    e_rms = sqrt((2.0 * n * sin(PHI / 2.0) * sin(PHI / 2.0) + sin(PHI) * sin(PHI)) / (n / 2.0));
    assert_near(acc.e_u_rms, e_rms, TOL_ROUND);
    assert_int_equal(acc.interpolated, 0);
    assert_true(isnan(acc.e_comp[VAL_SYY]));
    val_series_free(ref);
    val_series_free(run);
}

/* run = 1.1 ref: every relative error is exactly 0.1; the same series gives exactly 0. */
static void test_scaled_series(void **state)
{
    val_series *ref, *run;
    val_accuracy acc;
    int k;
    (void)state;
    ref = read_ok(write_series("smooth_ref.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    run = read_ok(write_series("smooth_scaled.csv", NULL, 0.0, 0.05, 101, -1, smooth_scaled));
    assert_int_equal(val_metrics_compare(run, ref, 0.05, 5.0, INFINITY, &acc), SPH_OK);
    assert_near(acc.e_u, 0.1, TOL_ROUND);
    assert_near(acc.e_u_rms, 0.1, TOL_ROUND);
    assert_near(acc.e_sigma, 0.1, TOL_ROUND);
    for (k = 0; k < VAL_NSIGMA; k++)
        assert_near(acc.e_comp[k], 0.1, TOL_ROUND);
    assert_int_equal(val_metrics_compare(ref, ref, 0.05, 5.0, INFINITY, &acc), SPH_OK);
    assert_true(acc.e_u == 0.0 && acc.e_sigma == 0.0 && acc.e_u_rms == 0.0);
    val_series_free(ref);
    val_series_free(run);
}

/* ||.||_F counts sigma_xy twice and includes sigma_zz: offsets of d give sqrt(2) d and d. */
static void constant_sigma(double t, double *v)
{
    memset(v, 0, 12 * sizeof *v);
    v[0] = 1.0 + t;
    v[2] = 1.0;
    energy_fill(t, v);
}
static void constant_sigma_xy(double t, double *v)
{
    constant_sigma(t, v);
    v[4] = 0.01;
}
static void constant_sigma_zz(double t, double *v)
{
    constant_sigma(t, v);
    v[5] = 0.01;
}

static void test_stress_frobenius_xy_twice_zz_included(void **state)
{
    val_series *ref, *xy, *zz;
    val_accuracy acc;
    (void)state;
    ref = read_ok(write_series("sig_ref.csv", NULL, 0.0, 0.5, 11, -1, constant_sigma));
    xy = read_ok(write_series("sig_xy.csv", NULL, 0.0, 0.5, 11, -1, constant_sigma_xy));
    zz = read_ok(write_series("sig_zz.csv", NULL, 0.0, 0.5, 11, -1, constant_sigma_zz));
    assert_int_equal(val_metrics_compare(xy, ref, 0.5, 5.0, INFINITY, &acc), SPH_OK);
    assert_near(acc.e_sigma, sqrt(2.0) * 0.01, TOL_ROUND);
    assert_near(acc.e_u, 0.0, TOL_ROUND);
    assert_int_equal(val_metrics_compare(zz, ref, 0.5, 5.0, INFINITY, &acc), SPH_OK);
    assert_near(acc.e_sigma, 0.01, TOL_ROUND);
    val_series_free(ref);
    val_series_free(xy);
    val_series_free(zz);
}

/* A row missing from the run or from the reference is an error naming file and line, not a spline. */
static void test_missing_time(void **state)
{
    val_series *ref, *gap;
    val_accuracy acc;
    const char *gpath;
    (void)state;
    ref = read_ok(write_series("mt_ref.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    gpath = write_series("mt_gap.csv", NULL, 0.0, 0.05, 101, 5, smooth_ref);
    gap = read_ok(gpath);
    sph_error_clear();
    assert_int_equal(val_metrics_compare(gap, ref, 0.05, 5.0, INFINITY, &acc), SPH_ETIME);
    assert_contains(sph_error_message(), gpath);
    assert_contains(sph_error_message(), ":7:"); /* header is line 1, t = 0.2 line 6, t = 0.3 line 7 */
    assert_contains(sph_error_message(), "missing output time");
    sph_error_clear();
    assert_int_equal(val_metrics_compare(ref, gap, 0.05, 5.0, INFINITY, &acc), SPH_ETIME);
    assert_contains(sph_error_message(), gpath);
    /* without an output interval a gap is judged against the median step */
    assert_int_equal(val_timegrid_check(gap, 0.0, -1.0), SPH_ETIME);
    val_series_free(ref);
    val_series_free(gap);
}

static void test_run_must_span_end_time(void **state)
{
    val_series *ref, *run;
    val_accuracy acc;
    (void)state;
    ref = read_ok(write_series("sp_ref.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    run = read_ok(write_series("sp_short.csv", NULL, 0.0, 0.05, 81, -1, smooth_ref));
    assert_int_equal(val_metrics_compare(run, ref, 0.05, 5.0, INFINITY, &acc), SPH_ETIME);
    assert_contains(sph_error_message(), "end time");
    val_series_free(ref);
    val_series_free(run);
}

static void expect_read_error(const char *path, int code, const char *needle)
{
    val_series *s = (val_series *)1;
    sph_error_clear();
    assert_int_equal(val_series_read(path, &s), code);
    assert_null(s);
    assert_contains(sph_error_message(), path);
    if (needle)
        assert_contains(sph_error_message(), needle);
}

static void test_nan_is_an_error(void **state)
{
    const char *p = write_text("nan.csv", "# method: sph\nt,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E\n"
                                          "0,0,0,0,0,0,0,1,0,0,0,1\n"
                                          "0.05,0.1,0,0,0,nan,0,1,0,0,0,1\n");
    const char *q = write_text("inf.csv", "t,ux\n0,0\n0.05,-inf\n");
    (void)state;
    expect_read_error(p, SPH_ENAN, ":4:");
    expect_read_error(p, SPH_ENAN, "'sxy'");
    expect_read_error(q, SPH_ENAN, ":3:");
}

static void test_mismatched_columns(void **state)
{
    const char *noxy = write_text("noxy.csv", "t,ux,uy,sxx,syy,szz,K,U,D,Whg,E\n0,0,0,1,0,0,1,0,0,0,1\n"
                                              "0.05,0,0,1,0,0,1,0,0,0,1\n");
    const char *extra = write_text("extra.csv", "t,ux,uy\n0,0,0\n0.05,1,2,3\n");
    const char *shortrow = write_text("short.csv", "t,ux,uy\n0,0,0\n0.05,1\n");
    const char *dup = write_text("dup.csv", "t,ux,ux\n0,0,0\n");
    val_series *ref, *run;
    val_accuracy acc;
    (void)state;
    ref = read_ok(write_series("mc_ref.csv", NULL, 0.0, 0.05, 2, -1, constant_sigma));
    run = read_ok(noxy);
    sph_error_clear();
    assert_int_equal(val_metrics_accuracy(run, ref, INFINITY, &acc), SPH_ECOLUMN);
    assert_contains(sph_error_message(), noxy);
    assert_contains(sph_error_message(), "'sxy'");
    sph_error_clear();
    assert_int_equal(val_metrics_accuracy(ref, run, INFINITY, &acc), SPH_ECOLUMN);
    assert_contains(sph_error_message(), "'sxy'");
    expect_read_error(extra, SPH_EFORMAT, ":3:");
    expect_read_error(shortrow, SPH_EFORMAT, ":3:");
    expect_read_error(dup, SPH_ECOLUMN, "'ux'");
    val_series_free(ref);
    val_series_free(run);
}

/* Columns are read by name: a permuted header with an extra column gives the same metrics. */
static void test_columns_read_by_name(void **state)
{
    const char *p = tmp_path("permuted.csv");
    FILE *f = fopen(p, "w");
    val_series *ref, *run, *perm;
    val_accuracy a, b;
    int i;
    (void)state;
    assert_non_null(f);
    fputs("# method: sph\nextra,E,Whg,D,U,K,szz,sxy,syy,sxx,uy,ux,t,hg\n", f);
    for (i = 0; i < 101; i++) {
        double t = 0.05 * i, v[12];
        int k;
        smooth_scaled(t, v);
        fprintf(f, "42");
        for (k = 10; k >= 0; k--)
            fprintf(f, ",%.17g", v[k]);
        fprintf(f, ",%.17g,0\n", t);
    }
    fclose(f);
    ref = read_ok(write_series("cn_ref.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    run = read_ok(write_series("cn_run.csv", NULL, 0.0, 0.05, 101, -1, smooth_scaled));
    perm = read_ok(p);
    assert_int_equal(val_metrics_compare(run, ref, 0.05, 5.0, INFINITY, &a), SPH_OK);
    assert_int_equal(val_metrics_compare(perm, ref, 0.05, 5.0, INFINITY, &b), SPH_OK);
    assert_near(a.e_u, b.e_u, 0.0);
    assert_near(a.e_sigma, b.e_sigma, 0.0);
    assert_near(b.e_u, 0.1, TOL_ROUND);
    val_series_free(ref);
    val_series_free(run);
    val_series_free(perm);
}

static void test_empty_file(void **state)
{
    (void)state;
    expect_read_error(write_text("empty.csv", ""), SPH_EEMPTY, "empty file");
    expect_read_error(write_text("comments.csv", "# method: fem\n# case: swing\n\n"), SPH_EEMPTY, "no header");
    expect_read_error(write_text("header_only.csv", "# method: fem\nt,ux,uy\n"), SPH_EEMPTY, ":2:");
    expect_read_error(tmp_path("does-not-exist.csv"), SPH_EIO, "cannot open");
}

static void test_metadata_and_time_order(void **state)
{
    const char *p = write_text("meta.csv", "# method: sph\n# particles: 441\n# est_err_u: 0.002\n"
                                           "t,ux\n0,0\n0.05,1\n");
    const char *back = write_text("back.csv", "t,ux\n0,0\n0.1,1\n0.05,2\n");
    val_series *s = read_ok(p);
    (void)state;
    assert_string_equal(val_series_meta(s, "method"), "sph");
    assert_string_equal(val_series_meta(s, "particles"), "441");
    assert_null(val_series_meta(s, "kernel"));
    assert_int_equal(val_series_line(s, 1), 6);
    val_series_free(s);
    expect_read_error(back, SPH_ETIME, ":4:");
}

/* Reference on a 5x finer grid, run on the output grid: cubic-spline interpolation error of the
   natural spline is (5/384) h^4 max|f''''| ~ 1e-9 here (f'' = 0 at both ends, so the natural end
   conditions are exact to leading order); 1e-7 leaves margin. */
static void test_different_time_grids_spline(void **state)
{
    val_series *fine, *coarse, *scaled, *far, *part;
    val_accuracy acc;
    (void)state;
    fine = read_ok(write_series("grid_fine.csv", NULL, 0.0, 0.01, 501, -1, smooth_ref));
    coarse = read_ok(write_series("grid_coarse.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    scaled = read_ok(write_series("grid_scaled.csv", NULL, 0.0, 0.05, 101, -1, smooth_scaled));
    far = read_ok(write_series("grid_far.csv", NULL, 10.0, 0.01, 501, -1, smooth_ref));
    part = read_ok(write_series("grid_part.csv", NULL, 0.0, 0.01, 401, -1, smooth_ref));
    assert_int_equal(val_metrics_compare(coarse, fine, 0.05, 5.0, INFINITY, &acc), SPH_OK);
    assert_int_equal(acc.interpolated, 1);
    assert_true(acc.e_u < 1e-7);
    assert_true(acc.e_sigma < 1e-7);
    assert_int_equal(val_metrics_compare(scaled, fine, 0.05, 5.0, INFINITY, &acc), SPH_OK);
    assert_near(acc.e_u, 0.1, 1e-7);
    assert_near(acc.e_sigma, 0.1, 1e-7);
    sph_error_clear();
    assert_int_equal(val_metrics_compare(coarse, far, 0.05, 5.0, INFINITY, &acc), SPH_ERANGE);
    assert_contains(sph_error_message(), "do not overlap");
    assert_contains(sph_error_message(), val_series_path(far));
    sph_error_clear();
    assert_int_equal(val_metrics_compare(coarse, part, 0.05, 5.0, INFINITY, &acc), SPH_ERANGE);
    assert_contains(sph_error_message(), val_series_path(part));
    val_series_free(fine);
    val_series_free(coarse);
    val_series_free(scaled);
    val_series_free(far);
    val_series_free(part);
}

static void energy_leak(double t, double *v)
{
    memset(v, 0, 12 * sizeof *v);
    v[6] = 0.5 * (1.0 - 0.01 * t / 5.0);
    v[7] = 0.5 * (1.0 - 0.01 * t / 5.0);
    v[8] = 0.004 * t / 5.0;
    v[9] = 0.006 * t / 5.0 + (t > 2.49 && t < 2.51 ? 1e-4 : 0.0);
    v[11] = t > 1.99 && t < 2.01 ? 0.3 : 0.01;
}

/* E = K + U loses 1 % linearly, D + W_hg takes 1 % back except 1e-4 at t = 2.5; hg peaks at 0.3. */
static void test_energy_drift_balance_hg(void **state)
{
    val_series *s;
    val_energy en;
    (void)state;
    s = read_ok(write_series("energy.csv", NULL, 0.0, 0.05, 101, -1, energy_leak));
    assert_int_equal(val_metrics_energy(s, INFINITY, &en), SPH_OK);
    assert_near(en.e0, 1.0, TOL_ROUND);
    assert_near(en.drift, 0.01, TOL_ROUND);
    assert_near(en.balance, 1e-4, TOL_ROUND);
    assert_int_equal(en.has_hg, 1);
    assert_near(en.hg, 0.3, TOL_ROUND);
    val_series_free(s);
}

/* A loaded body: K + U rises from 1 to 1.5 with the loads' work W_ext except 3e-3 at one time; the
 * balance subtracts W_ext and is relative to max_t E = 1.5. A W_ext column of zeros changes nothing. */
static void test_energy_external_work(void **state)
{
    char text[8192];
    size_t len = 0;
    int i, k;
    val_series *s;
    val_energy en;
    (void)state;
    for (k = 0; k < 2; k++) {
        len = (size_t)snprintf(text, sizeof text, "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,Wext\n");
        for (i = 0; i <= 20; i++) {
            double t = 0.05 * i, w = k ? 0.5 * t : 0.0, e = 1.0 + w + (i == 7 ? 3e-3 : 0.0);
            len += (size_t)snprintf(text + len, sizeof text - len, "%.17g,0,0,0,0,0,0,%.17g,%.17g,0,0,%.17g,%.17g\n", t,
                                    0.25 * e, 0.75 * e, e, w);
        }
        s = read_ok(write_text(k ? "loaded.csv" : "unloaded.csv", text));
        assert_int_equal(val_metrics_energy(s, INFINITY, &en), SPH_OK);
        assert_near(en.balance, k ? 3e-3 / 1.5 : 3e-3, TOL_ROUND);
        val_series_free(s);
    }
}

/* e = C dx^p: pairwise orders and the least-squares slope recover p to rounding. */
static void test_order_recovers_p(void **state)
{
    double dx[4] = {1.0 / 20, 1.0 / 40, 1.0 / 80, 1.0 / 160}, e[4], p = 1.7, C = 3.0;
    double d[4] = {0.05, -0.05, 0.05, -0.05}, x[4], y[4], mx = 0, my = 0, sxy = 0, sxx = 0;
    val_order_fit fit;
    int i;
    (void)state;
    for (i = 0; i < 4; i++)
        e[i] = C * pow(dx[i], p);
    for (i = 0; i < 3; i++)
        assert_near(val_order_pair(e[i], e[i + 1], dx[i], dx[i + 1]), p, TOL_ROUND);
    assert_int_equal(val_order_fit_loglog(dx, e, 4, &fit), SPH_OK);
    assert_near(fit.slope, p, TOL_ROUND);
    /* the intercept is extrapolated to log dx = 0, |log dx| <= 5: rounding grows tenfold at most */
    assert_near(fit.intercept, log(C), 1e-11);
    /* exact data: the residuals, hence sqrt(cov11), are rounding */
    assert_true(fit.stderr_slope < 1e-10);
    assert_int_equal(val_order_fit_loglog(dx, e, 2, &fit), SPH_OK);
    assert_near(fit.slope, p, TOL_ROUND);
    assert_true(isnan(fit.stderr_slope));
    /* perturbed data: slope against the closed-form least-squares formula, and a positive stderr */
    for (i = 0; i < 4; i++) {
        e[i] = C * pow(dx[i], p) * (1.0 + d[i]);
        x[i] = log(dx[i]);
        y[i] = log(e[i]);
        mx += x[i] / 4;
        my += y[i] / 4;
    }
    for (i = 0; i < 4; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    assert_int_equal(val_order_fit_loglog(dx, e, 4, &fit), SPH_OK);
    assert_near(fit.slope, sxy / sxx, TOL_ROUND);
    /* residuals of +-5 % noise over 4 levels give sqrt(s^2 / Sxx) = 0.0408 (computed independently) */
    assert_near(fit.stderr_slope, 0.0408396336, 1e-9);
    e[2] = 0.0;
    assert_int_equal(val_order_fit_loglog(dx, e, 4, &fit), SPH_EMATH);
    assert_true(isnan(val_order_pair(1.0, 0.0, 0.1, 0.05)));
}

/* The ladder with a failed level (NaN) and a zero error: the pair orders skip them (each level against the
   previous usable one), the fit over the usable levels recovers p; fewer than two usable levels: no slope. */
static void test_order_pairs_skip_unusable(void **state)
{
    double dx[5] = {0.1, 0.05, 0.025, 0.0125, 0.00625}, e[5], pair[5], p = 2.0;
    size_t prev[5], i;
    val_order_fit fit;
    (void)state;
    for (i = 0; i < 5; i++)
        e[i] = 0.5 * pow(dx[i], p);
    e[1] = NAN;
    e[3] = 0.0;
    val_order_pairs(dx, e, 5, pair, prev);
    assert_true(isnan(pair[0]) && isnan(pair[1]) && isnan(pair[3]));
    assert_int_equal(prev[0], 5);
    assert_int_equal(prev[1], 5);
    assert_int_equal(prev[3], 5);
    assert_near(pair[2], p, TOL_ROUND);
    assert_int_equal(prev[2], 0);
    assert_near(pair[4], p, TOL_ROUND);
    assert_int_equal(prev[4], 2);
    assert_int_equal(val_order_fit_levels(dx, e, 5, &fit), SPH_OK);
    assert_int_equal(fit.n, 3);
    assert_near(fit.slope, p, TOL_ROUND);
    assert_near(fit.intercept, log(0.5), 1e-11);
    assert_true(fit.stderr_slope < 1e-10);
    assert_int_equal(val_order_fit_levels(dx, e, 2, &fit), SPH_OK);
    assert_int_equal(fit.n, 1);
    assert_true(isnan(fit.slope) && isnan(fit.intercept) && isnan(fit.stderr_slope));
}

static void test_order_dx_from_particles(void **state)
{
    (void)state;
    assert_near(val_order_dx(1.0, 1.0, 441), 1.0 / 20, TOL_ROUND);
    assert_near(val_order_dx(1.0, 1.0, 1681), 1.0 / 40, TOL_ROUND);
    assert_near(val_order_dx(2.0, 1.0, 41 * 21), 0.05, TOL_ROUND);
}

static const char *case_text =
    "[case]\nname = synth\n\n[time]\nend = 5\noutput = 0.05 ; interval\n\n"
    "[thresholds]\ne_u.441 = 0.06\ne_u.1681 = 0.03\ne_sigma = 0.25\nbalance = 1e-5\n"
    "expect_fail = standard, corrected-fd\n" VAL_TEST_CASE_WH;

/* The true error lies within ref_err of the measured one: a verdict is given only where that band
   does not straddle the threshold, and never PASS below the reference's own error. */
static void test_verdicts(void **state)
{
    (void)state;
    assert_int_equal(val_verdict_decide(0.04, 0.06, 0.01, 1, 0), VAL_VERDICT_PASS);
    assert_int_equal(val_verdict_decide(0.049, 0.06, 0.01, 1, 0), VAL_VERDICT_PASS);
    assert_int_equal(val_verdict_decide(0.055, 0.06, 0.01, 1, 0), VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(val_verdict_decide(0.065, 0.06, 0.01, 1, 0), VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(val_verdict_decide(0.071, 0.06, 0.01, 1, 0), VAL_VERDICT_FAIL);
    assert_int_equal(val_verdict_decide(0.005, 0.06, 0.01, 1, 0), VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(val_verdict_decide(0.05, 0.06, NAN, 1, 0), VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(val_verdict_decide(0.402, 0.25, 0.358, 1, 0), VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(val_verdict_decide(0.071, 0.06, 0.01, 1, 1), VAL_VERDICT_XFAIL);
    assert_int_equal(val_verdict_decide(0.065, 0.06, 0.01, 1, 1), VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(val_verdict_decide(0.04, 0.06, 0.01, 1, 1), VAL_VERDICT_PASS);
    assert_int_equal(val_verdict_decide(0.05, NAN, 0.01, 1, 0), VAL_VERDICT_INFO);
    assert_int_equal(val_verdict_decide(2e-5, 1e-5, NAN, 0, 0), VAL_VERDICT_FAIL);
    assert_int_equal(val_verdict_decide(1e-5, 1e-5, NAN, 0, 0), VAL_VERDICT_PASS);
}

static const val_row *find_row(const val_row *rows, size_t n, const char *metric)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (strcmp(rows[i].metric, metric) == 0)
            return &rows[i];
    fail_msg("no row %s", metric);
    return NULL;
}

static void run_compare(const char *gold_meta, const char *kernel, val_row *rows, size_t *n)
{
    sph_case *c;
    val_series *run, *gold, *matched;
    val_compare_input in = {0};
    assert_int_equal(sph_case_read(write_text("cmp.ini", case_text), &c), SPH_OK);
    run = read_ok(write_series("cmp_run.csv", "# method: sph\n# particles: 441\n", 0.0, 0.05, 101, -1,
                               smooth_scaled));
    gold = read_ok(write_series("cmp_gold.csv", gold_meta, 0.0, 0.01, 501, -1, smooth_ref));
    matched = read_ok(write_series("cmp_matched.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    in.c = c;
    in.kernel = kernel;
    in.particles = 441;
    in.run = run;
    in.gold = gold;
    in.matched = matched;
    in.matched_label = "fem m=10";
    in.paper = NULL;
    in.paper_label = NULL;
    sph_error_clear();
    if (val_compare_rows(&in, rows, n) != SPH_OK)
        fail_msg("%s", sph_error_message());
    val_series_free(run);
    val_series_free(gold);
    val_series_free(matched);
    sph_case_free(c);
}

/* An exact case's field rows: value = max_t e(t) / max_t |exact|(t) for each of eu_l2 ... es_max, against
 * "exact u*" with error 0; a threshold judges it (eu_l2 = 0.04 <= 0.05 passes, es_max = 0.3 > 0.2 fails). */
static void test_compare_field_errors(void **state)
{
    static const char *const fe[6] = {"eu_l2", "eu_max", "ev_l2", "ev_max", "es_l2", "es_max"};
    static const double want[6] = {0.04, 0.08, 0.01, 0.02, 0.15, 0.3};
    char text[16384];
    size_t len, n = 0;
    int i, k;
    sph_case *c;
    val_series *run;
    val_compare_input in = {0};
    val_row rows[VAL_COMPARE_MAX_ROWS];
    (void)state;
    assert_int_equal(sph_case_read(write_text("exact.ini", "[case]\nname = ex\n[time]\nend = 1\noutput = 0.05\n"
                                                            "[thresholds]\neu_l2 = 0.05\nes_max = 0.2\n" VAL_TEST_CASE_WH),
                                   &c),
                     SPH_OK);
    len = (size_t)snprintf(text, sizeof text, "# case: ex\nt,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,Wext,eu_l2,eu_max,ev_l2,"
                                              "ev_max,es_l2,es_max,nu_l2,nu_max,nv_l2,nv_max,ns_l2,ns_max\n");
    for (i = 0; i <= 20; i++) {
        double t = 0.05 * i, x = sin(3.0 * t) + 2.0; /* peaks between output times: max_t is over the grid */
        len += (size_t)snprintf(text + len, sizeof text - len, "%.17g,%.17g,0,%.17g,0,0,0,1,1,0,0,2,0", t, x, x);
        for (k = 0; k < 6; k++) /* errors peak at t = 1 with want[k] * 3 */
            len += (size_t)snprintf(text + len, sizeof text - len, ",%.17g", want[k] * 3.0 * t);
        for (k = 0; k < 6; k++)
            len += (size_t)snprintf(text + len, sizeof text - len, ",%.17g", k % 2 ? x : 3.0); /* l2: 3; max: x(t) */
        len += (size_t)snprintf(text + len, sizeof text - len, "\n");
    }
    run = read_ok(write_text("exact_run.csv", text));
    in.c = c;
    in.kernel = "corrected";
    in.particles = 441;
    in.run = run;
    in.gold = run;
    in.matched = NULL;
    in.matched_label = NULL;
    in.paper = NULL;
    in.paper_label = NULL;
    sph_error_clear();
    if (val_compare_rows(&in, rows, &n) != SPH_OK)
        fail_msg("%s", sph_error_message());
    for (k = 0; k < 6; k++) {
        const val_row *r = find_row(rows, n, fe[k]);
        double norm = 0.0;
        for (i = 0; i <= 20; i++)
            norm = fmax(norm, k % 2 ? sin(3.0 * 0.05 * i) + 2.0 : 3.0);
        assert_near(r->value, want[k] * 3.0 / norm, 1e-12);
        assert_string_equal(r->reference, "exact u*");
        assert_true(r->ref_err == 0.0);
    }
    assert_int_equal(find_row(rows, n, "eu_l2")->verdict, VAL_VERDICT_PASS);
    assert_int_equal(find_row(rows, n, "es_max")->verdict, VAL_VERDICT_FAIL);
    assert_int_equal(find_row(rows, n, "ev_l2")->verdict, VAL_VERDICT_INFO);
    val_series_free(run);
    sph_case_free(c);
}

/* End to end on one run: the 10 % error fails e_u <= 6 %, passes e_sigma <= 25 %, and turns
   inconclusive when the gold's own error (20 %) exceeds it. */
static void test_compare_rows_verdicts(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    const val_row *r;
    (void)state;
    run_compare("# method: fem\n# est_err_u: 1e-4\n# est_err_sigma: 1e-4\n", "corrected", rows, &n);
    r = find_row(rows, n, "e_u");
    assert_near(r->value, 0.1, 1e-7);
    assert_near(r->threshold, 0.06, 0.0);
    assert_near(r->ref_err, 1e-4, 0.0);
    assert_int_equal(r->verdict, VAL_VERDICT_FAIL);
    assert_near(r->matched.value, 0.1, TOL_ROUND);
    assert_true(r->matched.ref_err < 1e-7);
    assert_true(isnan(r->paper.value));
    assert_int_equal(find_row(rows, n, "e_sigma")->verdict, VAL_VERDICT_PASS);
    assert_int_equal(find_row(rows, n, "e_u_rms")->verdict, VAL_VERDICT_INFO);
    assert_int_equal(find_row(rows, n, "balance")->verdict, VAL_VERDICT_PASS);
    assert_int_equal(find_row(rows, n, "drift")->verdict, VAL_VERDICT_INFO);
    find_row(rows, n, "hg");
    assert_int_equal(val_compare_count(rows, n, VAL_VERDICT_FAIL), 1);

    run_compare("# est_err_u: 0.2\n# est_err_sigma: 0.2\n", "corrected", rows, &n);
    assert_int_equal(find_row(rows, n, "e_u")->verdict, VAL_VERDICT_INCONCLUSIVE);
    assert_int_equal(find_row(rows, n, "e_sigma")->verdict, VAL_VERDICT_INCONCLUSIVE);

    run_compare("# est_err_u: 1e-4\n# est_err_sigma: 1e-4\n", "standard", rows, &n);
    assert_int_equal(find_row(rows, n, "e_u")->verdict, VAL_VERDICT_XFAIL);
    assert_int_equal(val_compare_count(rows, n, VAL_VERDICT_FAIL), 0);
}

static void test_rows_roundtrip(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS], *back;
    size_t n, m, i;
    const char *p = tmp_path("rows.csv");
    FILE *f;
    (void)state;
    run_compare("# est_err_u: 1e-4\n# est_err_sigma: 1e-4\n", "corrected", rows, &n);
    f = fopen(p, "w");
    assert_non_null(f);
    assert_int_equal(val_csv_write_records(f, &val_rows_record, rows, n), SPH_OK);
    fclose(f);
    {
        void *mem;
        assert_int_equal(val_csv_read_records(p, &val_rows_record, &mem, &m), SPH_OK);
        back = mem;
    }
    assert_int_equal(m, n);
    for (i = 0; i < n; i++) {
        assert_string_equal(back[i].metric, rows[i].metric);
        assert_int_equal(back[i].verdict, rows[i].verdict);
        assert_int_equal(back[i].particles, 441);
        if (!isnan(rows[i].value))
            assert_near(back[i].value, rows[i].value, 1e-9 * fabs(rows[i].value));
    }
    free(back);
}

/* Free body: dP = |(3e-3, -4e-3)| = 5e-3 and dL = 5e-4 at t = 5; clamped cases get no momentum rows. */
static void test_momentum_free_body(void **state)
{
    const char *p = tmp_path("momentum.csv");
    FILE *f = fopen(p, "w");
    val_series *s;
    val_momentum mo;
    int i;
    (void)state;
    assert_non_null(f);
    fputs("t,Px,Py,Lz\n", f);
    for (i = 0; i <= 100; i++) {
        double t = 0.05 * i;
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", t, 0.1 + 3e-3 * t / 5.0, -4e-3 * t / 5.0, 1.0 - 1e-4 * t);
    }
    fclose(f);
    s = read_ok(p);
    assert_int_equal(val_metrics_momentum(s, &mo), SPH_OK);
    assert_near(mo.dp, 5e-3, TOL_ROUND);
    assert_near(mo.dl, 5e-4, TOL_ROUND);
    val_series_free(s);
    {
        val_row rows[VAL_COMPARE_MAX_ROWS];
        size_t n, i2;
        run_compare("# est_err_u: 1e-4\n# est_err_sigma: 1e-4\n", "corrected", rows, &n);
        for (i2 = 0; i2 < n; i2++)
            assert_string_not_equal(rows[i2].metric, "momentum");
    }
}

/* The window: a run that equals the reference up to t = 2.5 and departs linearly after it,
   ux += 0.1 (t - 2.5), sxx += 0.3 (t - 2.5). The reference ux = sin(pi t / 2), sxx = 2 sin(pi t / 2)
   peaks at 1 and 2 (t = 1 and 5, both on the 0.05 output grid). */
#define WIN_T 2.5

static void window_depart(double t, double *v)
{
    double d = t > WIN_T ? t - WIN_T : 0.0;
    sine_ref(t, v);
    v[0] += 0.1 * d;
    v[2] += 0.3 * d;
}

static const char *window_case(const char *name, const char *window)
{
    char text[512];
    snprintf(text, sizeof text,
             "[case]\nname = synth\n\n[time]\nend = 5\noutput = 0.05\n\n"
             "[thresholds]\nwindow = %s\ne_u = 0.06\ne_sigma = 0.25\n" VAL_TEST_CASE_WH,
             window);
    return write_text(name, text);
}

static int window_compare(const char *window, const char *gold_meta, val_row *rows, size_t *n)
{
    sph_case *c;
    val_series *run, *gold, *matched;
    val_compare_input in = {0};
    int rc;
    assert_int_equal(sph_case_read(window_case("win.ini", window), &c), SPH_OK);
    run = read_ok(write_series("win_run.csv", "# particles: 441\n", 0.0, 0.05, 101, -1, window_depart));
    gold = read_ok(write_series("win_gold.csv", gold_meta, 0.0, 0.05, 101, -1, sine_ref));
    matched = read_ok(write_series("win_matched.csv", NULL, 0.0, 0.05, 101, -1, sine_ref));
    memset(&in, 0, sizeof in);
    in.c = c;
    in.kernel = "corrected";
    in.particles = 441;
    in.run = run;
    in.gold = gold;
    in.matched = matched;
    in.matched_label = "fem m=10";
    sph_error_clear();
    rc = val_compare_rows(&in, rows, n);
    val_series_free(run);
    val_series_free(gold);
    val_series_free(matched);
    sph_case_free(c);
    return rc;
}

static const char *const win_gold_meta = "# est_window_tmax: 3\n# est_err_u_window: 1e-3\n"
                                         "# est_err_sigma_window: 2e-3\n# est_err_u: 0.05\n# est_err_sigma: 0.7\n";

static void test_window_rows(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    const val_row *r;
    (void)state;
    if (window_compare("2.5", win_gold_meta, rows, &n) != SPH_OK)
        fail_msg("%s", sph_error_message());
    /* within the window the run equals the reference on the same times (no spline): 0 to rounding */
    r = find_row(rows, n, "e_u");
    assert_near(r->value, 0.0, TOL_ROUND);
    assert_string_equal(r->reference, "gold t<=2.5");
    assert_near(r->ref_err, 1e-3, 0.0);
    assert_near(r->threshold, 0.06, 0.0);
    assert_near(r->matched.value, 0.0, TOL_ROUND);
    /* 0 is below the gold's own error over the window: never PASS (SPEC) */
    assert_int_equal(r->verdict, VAL_VERDICT_INCONCLUSIVE);
    r = find_row(rows, n, "e_sigma");
    assert_near(r->value, 0.0, TOL_ROUND);
    assert_near(r->ref_err, 2e-3, 0.0);
    assert_near(find_row(rows, n, "e_u_rms")->value, 0.0, TOL_ROUND);
    /* over the full run: max |du| = 0.1 * 2.5 at t = 5 over max |u_ref| = 1; the stress 0.75 / 2 */
    r = find_row(rows, n, "e_u_full");
    assert_near(r->value, 0.25, TOL_ROUND);
    assert_string_equal(r->reference, "gold");
    assert_near(r->ref_err, 0.05, 0.0);
    assert_true(isnan(r->threshold));
    assert_int_equal(r->verdict, VAL_VERDICT_INFO);
    assert_near(r->matched.value, 0.25, TOL_ROUND);
    r = find_row(rows, n, "e_sigma_full");
    assert_near(r->value, 0.375, TOL_ROUND);
    assert_near(r->ref_err, 0.7, 0.0);
    assert_int_equal(r->verdict, VAL_VERDICT_INFO);
    assert_near(find_row(rows, n, "e_sxx_full")->value, 0.375, TOL_ROUND);
    find_row(rows, n, "e_u_rms_full");
    /* energy stays over the full run, with no window in its reference */
    assert_string_equal(find_row(rows, n, "balance")->reference, "E(0)");
}

static void test_window_beyond_gold_is_an_error(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    (void)state;
    assert_int_equal(window_compare("3.5", win_gold_meta, rows, &n), SPH_EFORMAT);
    assert_contains(sph_error_message(), "win_gold.csv");
    assert_contains(sph_error_message(), "est_window_tmax");
}

static void test_window_needs_gold_window_keys(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    (void)state;
    assert_int_equal(window_compare("2.5", "# est_err_u: 0.05\n# est_err_sigma: 0.7\n", rows, &n), SPH_EINVAL);
    assert_contains(sph_error_message(), "win_gold.csv");
    assert_contains(sph_error_message(), "est_window_tmax");
    assert_int_equal(window_compare("2.5", "# est_window_tmax: 3\n# est_err_u_window: 1e-3\n# est_err_u: 0.05\n",
                                    rows, &n),
                     SPH_EINVAL);
    assert_contains(sph_error_message(), "est_err_sigma_window");
}

static void test_thresholds_window(void **state)
{
    sph_case *c;
    (void)state;
    assert_int_equal(sph_case_read(window_case("win_ok.ini", "3.5"), &c), SPH_OK);
    assert_near(c->window, 3.5, 0.0);
    assert_near(sph_case_threshold(c, "e_u", 441), 0.06, 0.0);
    sph_case_free(c);
    assert_int_equal(sph_case_read(write_text("nowin.ini", case_text), &c), SPH_OK);
    assert_true(isnan(c->window));
    sph_case_free(c);
}

static void test_metadata_mismatch_is_an_error(void **state)
{
    sph_case *c;
    val_series *run, *gold;
    val_compare_input in = {0};
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    (void)state;
    assert_int_equal(sph_case_read(write_text("mm.ini", case_text), &c), SPH_OK);
    run = read_ok(write_series("mm_run.csv", "# kernel: standard\n", 0.0, 0.05, 101, -1, smooth_ref));
    gold = read_ok(write_series("mm_gold.csv", NULL, 0.0, 0.05, 101, -1, smooth_ref));
    memset(&in, 0, sizeof in);
    in.c = c;
    in.kernel = "corrected";
    in.particles = 441;
    in.run = run;
    in.gold = gold;
    sph_error_clear();
    assert_int_equal(val_compare_rows(&in, rows, &n), SPH_EFORMAT);
    assert_contains(sph_error_message(), "kernel standard");
    val_series_free(run);
    val_series_free(gold);
    sph_case_free(c);
}

/* Two series on the same times (sph_compare --series, femdiff): e_u, e_sigma of a against b and the
   energy drift of a, by hand: u_a - u_b = (0,0), (3,0), (0,-8) against |u_b| = 0, 4, 6; sigma_a -
   sigma_b = 0, xy = 1 (counted twice: sqrt 2), zz = -2 against ||sigma_b|| = 1, 2, 2; E_a = 2, 3, 4. */
static void test_two_series(void **state)
{
    const char *a = write_text("diff-a.csv", "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E\n"
                                             "0,0,0,1,0,0,0,1,1,0,0,2\n1,3,4,0,2,1,0,1,2,0,0,3\n"
                                             "2,6,8,0,0,0,0,2,2,0,0,4\n");
    const char *b = write_text("diff-b.csv", "# case: any\nt,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E\n"
                                             "0,0,0,1,0,0,0,1,1,0,0,2\n1,0,4,0,2,0,0,1,1,0,0,2\n"
                                             "2,6,0,0,0,0,2,1,1,0,0,2\n");
    const char *c = write_text("diff-c.csv", "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E\n"
                                             "0,0,0,1,0,0,0,1,1,0,0,2\n1,0,4,0,2,0,0,1,1,0,0,2\n"
                                             "2.5,6,0,0,0,0,2,1,1,0,0,2\n");
    val_series *sa, *sb, *sc;
    val_accuracy acc;
    val_energy en;
    (void)state;
    assert_int_equal(val_series_read(a, &sa), SPH_OK);
    assert_int_equal(val_series_read(b, &sb), SPH_OK);
    assert_int_equal(val_series_read(c, &sc), SPH_OK);
    assert_int_equal(val_metrics_diff(sa, sb, INFINITY, &acc, &en), SPH_OK);
    assert_near(acc.e_u, 8.0 / 6.0, TOL_ROUND);
    assert_near(acc.e_sigma, 1.0, TOL_ROUND);
    assert_near(en.drift, 1.0, TOL_ROUND);
    assert_int_equal(acc.interpolated, 0);
    /* over t <= 1: the first two rows */
    assert_int_equal(val_metrics_diff(sa, sb, 1.0, &acc, &en), SPH_OK);
    assert_int_equal(acc.nrows, 2);
    assert_near(acc.e_u, 0.75, TOL_ROUND);
    assert_near(acc.e_sigma, sqrt(2.0) / 2.0, TOL_ROUND);
    assert_near(en.drift, 0.5, TOL_ROUND);
    /* other output times: an error naming both files, not an interpolation */
    sph_error_clear();
    assert_int_equal(val_metrics_diff(sa, sc, INFINITY, &acc, &en), SPH_ETIME);
    assert_non_null(strstr(sph_error_message(), "diff-a.csv"));
    assert_non_null(strstr(sph_error_message(), "diff-c.csv"));
    val_series_free(sa);
    val_series_free(sb);
    val_series_free(sc);
}

/* The grade mode (sph_compare --grade, validate/sph-grade): a series from another code, named "other". */
static const char *const grade_gold_meta = "# est_err_u: 0\n# est_err_sigma: 0\n";

static int grade_rows(const char *run_path, const char *gold_path, long particles, val_row *rows, size_t *n)
{
    sph_case *c;
    val_series *run, *gold;
    val_compare_input in = {0};
    int rc;
    assert_int_equal(sph_case_read(write_text("grade.ini", case_text), &c), SPH_OK);
    run = read_ok(run_path);
    gold = read_ok(gold_path);
    in.c = c;
    in.kernel = "other";
    in.particles = particles;
    in.run = run;
    in.gold = gold;
    in.grade = 1;
    sph_error_clear();
    rc = val_compare_rows(&in, rows, n);
    val_series_free(run);
    val_series_free(gold);
    sph_case_free(c);
    return rc;
}

static void smooth_ux_shift(double t, double *v)
{
    smooth_ref(t, v);
    v[0] += 0.01;
}

/* ux + 0.01 at every t: |u - u_gold| = 0.01 at every t, so e_u = 0.01 / max_t |u_gold| over the same
   output times; the stress is untouched (e_sigma = 0 exactly). */
static void test_grade_known_shift(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n, i;
    double umax = 0.0;
    const char *gold = write_series("grade_gold.csv", grade_gold_meta, 0.0, 0.05, 101, -1, smooth_ref);
    const char *run = write_series("grade_shift.csv", "# code: other 1.0\n", 0.0, 0.05, 101, -1, smooth_ux_shift);
    (void)state;
    for (i = 0; i < 101; i++) {
        double v[12];
        smooth_ref(i * 0.05, v);
        umax = fmax(umax, hypot(v[0], v[1]));
    }
    assert_int_equal(grade_rows(run, gold, 441, rows, &n), SPH_OK);
    /* TOL_ROUND: the values go through "%.17g", the shift 0.01 comes back to a few ulps of |u| ~ 1 */
    assert_near(find_row(rows, n, "e_u")->value, 0.01 / umax, TOL_ROUND);
    assert_near(find_row(rows, n, "e_sigma")->value, 0.0, 0.0);
    assert_int_equal(find_row(rows, n, "e_u")->verdict, VAL_VERDICT_PASS); /* 0.0095 + 0 <= 0.06 */
    assert_string_equal(find_row(rows, n, "e_u")->kernel, "other");
    assert_int_equal(find_row(rows, n, "e_u")->particles, 441);
}

/* Only t, ux, uy, sxx, syy, sxy, szz: the accuracy rows, no drift, balance or hg row (never a 0). */
static void test_grade_required_columns_only(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n, i;
    const char *gold = write_series("grade_gold.csv", grade_gold_meta, 0.0, 0.05, 101, -1, smooth_ref);
    const char *path = tmp_path("grade_min.csv");
    FILE *f = fopen(path, "w");
    (void)state;
    assert_non_null(f);
    fputs("t,ux,uy,sxx,syy,sxy,szz\n", f);
    for (i = 0; i < 101; i++) {
        double v[12];
        int k;
        smooth_ux_shift(i * 0.05, v);
        fprintf(f, "%.17g", i * 0.05);
        for (k = 0; k < 6; k++)
            fprintf(f, ",%.17g", v[k]);
        fputc('\n', f);
    }
    fclose(f);
    assert_int_equal(grade_rows(path, gold, 441, rows, &n), SPH_OK);
    assert_int_equal(n, 3 + VAL_NSIGMA); /* e_u, e_u_rms, e_sigma and the four components */
    for (i = 0; i < n; i++)
        assert_true(strcmp(rows[i].metric, "drift") && strcmp(rows[i].metric, "balance") &&
                    strcmp(rows[i].metric, "hg"));
    assert_true(find_row(rows, n, "e_u")->value > 0.0);
}

/* The gold graded against itself: every error exactly 0 (the same numbers subtracted), every row with a
   threshold PASS (the gold's stated error is 0 here: a non-zero one makes 0 < ref_err inconclusive);
   without a particle count only the generic thresholds apply (e_u has none in case_text). */
static void test_grade_same_series(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n, i, judged = 0;
    const char *gold = write_series("grade_gold.csv", grade_gold_meta, 0.0, 0.05, 101, -1, smooth_ref);
    (void)state;
    assert_int_equal(grade_rows(gold, gold, 441, rows, &n), SPH_OK);
    for (i = 0; i < n; i++) {
        if (!strcmp(rows[i].metric, "drift") || !strcmp(rows[i].metric, "balance") || !strcmp(rows[i].metric, "hg"))
            continue;
        if (!isnan(rows[i].value))
            assert_near(rows[i].value, 0.0, 0.0);
        if (!isnan(rows[i].threshold)) {
            assert_int_equal(rows[i].verdict, VAL_VERDICT_PASS);
            judged++;
        }
    }
    assert_int_equal(judged, 2); /* e_u.441, e_sigma */
    assert_int_equal(find_row(rows, n, "balance")->verdict, VAL_VERDICT_PASS); /* E = K + U = 1, D = Whg = 0 */
    assert_int_equal(grade_rows(gold, gold, 0, rows, &n), SPH_OK);
    assert_true(isnan(find_row(rows, n, "e_u")->threshold));
    assert_near(find_row(rows, n, "e_sigma")->threshold, 0.25, 0.0);
    assert_int_equal(find_row(rows, n, "e_sigma")->particles, 0);
}

/* A code named like an expected-fail kernel is not excused: grading knows no kernels. */
static void test_grade_no_expected_fail(void **state)
{
    val_row rows[VAL_COMPARE_MAX_ROWS];
    size_t n;
    sph_case *c;
    val_series *run, *gold;
    val_compare_input in = {0};
    (void)state;
    assert_int_equal(sph_case_read(write_text("grade.ini", case_text), &c), SPH_OK);
    gold = read_ok(write_series("grade_gold.csv", grade_gold_meta, 0.0, 0.05, 101, -1, smooth_ref));
    run = read_ok(write_series("grade_scaled.csv", "# kernel: corrected\n", 0.0, 0.05, 101, -1, smooth_scaled));
    in.c = c;
    in.kernel = "standard";
    in.particles = 441;
    in.run = run;
    in.gold = gold;
    in.grade = 1;
    assert_int_equal(val_compare_rows(&in, rows, &n), SPH_OK);
    assert_int_equal(find_row(rows, n, "e_u")->verdict, VAL_VERDICT_FAIL); /* 0.1 > 0.06 */
    val_series_free(run);
    val_series_free(gold);
    sph_case_free(c);
}

/* A count from a command line or a run's metadata: digits only, positive, no overflow; a trailing
   character, a sign, a blank, zero or a value past LONG_MAX is refused, never truncated. */
static void test_count(void **state)
{
    static const char *const bad[] = {"", "0", "-5", "+5", " 5", "5 ", "1681abc", "1e3", "0x10",
                                      "99999999999999999999999"};
    long n = 0;
    size_t i;
    (void)state;
    assert_int_equal(val_cli_count("1681", &n), 0);
    assert_int_equal(n, 1681);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        n = 7;
        assert_int_equal(val_cli_count(bad[i], &n), -1);
        assert_int_equal(n, 7);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shifted_sine_known_max_error),
        cmocka_unit_test(test_grade_known_shift),
        cmocka_unit_test(test_grade_required_columns_only),
        cmocka_unit_test(test_grade_same_series),
        cmocka_unit_test(test_grade_no_expected_fail),
        cmocka_unit_test(test_scaled_series),
        cmocka_unit_test(test_stress_frobenius_xy_twice_zz_included),
        cmocka_unit_test(test_missing_time),
        cmocka_unit_test(test_run_must_span_end_time),
        cmocka_unit_test(test_nan_is_an_error),
        cmocka_unit_test(test_mismatched_columns),
        cmocka_unit_test(test_columns_read_by_name),
        cmocka_unit_test(test_empty_file),
        cmocka_unit_test(test_metadata_and_time_order),
        cmocka_unit_test(test_different_time_grids_spline),
        cmocka_unit_test(test_energy_drift_balance_hg),
        cmocka_unit_test(test_energy_external_work),
        cmocka_unit_test(test_compare_field_errors),
        cmocka_unit_test(test_order_recovers_p),
        cmocka_unit_test(test_order_pairs_skip_unusable),
        cmocka_unit_test(test_order_dx_from_particles),
        cmocka_unit_test(test_verdicts),
        cmocka_unit_test(test_compare_rows_verdicts),
        cmocka_unit_test(test_rows_roundtrip),
        cmocka_unit_test(test_momentum_free_body),
        cmocka_unit_test(test_metadata_mismatch_is_an_error),
        cmocka_unit_test(test_window_rows),
        cmocka_unit_test(test_window_beyond_gold_is_an_error),
        cmocka_unit_test(test_window_needs_gold_window_keys),
        cmocka_unit_test(test_thresholds_window),
        cmocka_unit_test(test_two_series),
        cmocka_unit_test(test_count),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("sph_compare", tests, NULL, NULL);
}
